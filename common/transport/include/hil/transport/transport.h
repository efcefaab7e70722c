#pragma once
/// @file transport.h
/// Everything of hil_transport, the one thin layer over Fast DDS 2.9.1.

#include "hil/transport/convert.h"
#include "hil/transport/counters.h"
#include "hil/transport/idl_text.h"
#include "hil/transport/participant.h"
#include "hil/transport/qos.h"
#include "hil/transport/reader.h"
#include "hil/transport/shm.h"
#include "hil/transport/types.h"
#include "hil/transport/waiter.h"
#include "hil/transport/writer.h"
