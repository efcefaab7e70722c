#pragma once
/// @file shm.h
/// The files Fast DDS keeps in /dev/shm: the shared-memory transport's
/// segments and port queues (`fastrtps_*`, with their `*_el` lock files and
/// `sem.fastrtps_*` semaphores) and data-sharing pools (`fast_datasharing_*`).
/// A clean shutdown removes this process's own; a killed process leaves
/// them behind (`fastdds shm clean` removes only the first kind). Used by
/// tests and the launcher to check and clean. Not real-time.

#include <string>
#include <vector>

namespace hil::transport {

/// True for a /dev/shm file name that Fast DDS creates.
bool is_fastdds_shm_name(const std::string& file_name) noexcept;

/// Names (not paths) of the Fast DDS files in `dir`, sorted.
std::vector<std::string> fastdds_shm_files(const std::string& dir = "/dev/shm");

/// Names of the Fast DDS files in /dev/shm this process has mapped or open
/// now (from /proc/self/maps and /proc/self/fd), sorted. These are the files
/// this process's participants must leave behind them to no one - except the
/// per-port queue files other processes on the same domain share.
std::vector<std::string> fastdds_shm_files_of_this_process();

}  // namespace hil::transport
