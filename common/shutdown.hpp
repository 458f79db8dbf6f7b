#pragma once
/// @file
/// SIGINT/SIGTERM handling. install() blocks the two signals in the calling
/// thread (and so in every thread started after it, DDS's included) and
/// waits for them on a thread of its own, so that a signal only sets a flag
/// and main() returns through its destructors: participants are deleted and
/// nothing is left in /dev/shm.

#include <chrono>

namespace tiago::shutdown {

/// Call first in main(), before any thread exists. Idempotent.
void install();

/// True once SIGINT or SIGTERM arrived (or request() was called).
bool requested();

/// Asks the program to stop, as a signal would.
void request();

/// Waits up to `timeout` of wall time for a stop request; true if one came.
bool wait_for(std::chrono::milliseconds timeout);

}  // namespace tiago::shutdown
