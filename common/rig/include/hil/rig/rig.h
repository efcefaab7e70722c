#pragma once
/// @file rig.h
/// Everything of hil_rig.

#include "hil/rig/command_intake.h"
#include "hil/rig/controller_shell.h"
#include "hil/rig/fault_injection.h"
#include "hil/rig/frame_join.h"
#include "hil/rig/frame_window.h"
#include "hil/rig/inputs.h"
#include "hil/rig/realtime.h"
#include "hil/rig/rig_config.h"
#include "hil/rig/run_collector.h"
#include "hil/rig/service_runtime.h"
#include "hil/rig/stats.h"
#include "hil/rig/topic_types.h"
#include "hil/rig/topics.h"
