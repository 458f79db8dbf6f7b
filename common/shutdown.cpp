#include "common/shutdown.hpp"

#include <pthread.h>
#include <signal.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>

namespace tiago::shutdown {
namespace {

std::atomic<bool> g_requested{false};
std::mutex g_mutex;
std::condition_variable g_cv;
std::once_flag g_once;

void notify() {
  // Taking the lock orders the flag before a waiter's predicate check.
  { std::lock_guard lock(g_mutex); }
  g_cv.notify_all();
}

void signal_thread(sigset_t set) {
  int sig = 0;
  // One signal asks for a clean stop; a second one is the user insisting.
  while (sigwait(&set, &sig) == 0) {
    if (g_requested.exchange(true)) {
      signal(sig, SIG_DFL);
      pthread_sigmask(SIG_UNBLOCK, &set, nullptr);
      raise(sig);
    }
    notify();
  }
}

}  // namespace

void install() {
  std::call_once(g_once, [] {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &set, nullptr);
    std::thread(signal_thread, set).detach();
  });
}

bool requested() { return g_requested.load(); }

void request() {
  g_requested = true;
  notify();
}

bool wait_for(std::chrono::milliseconds timeout) {
  std::unique_lock lock(g_mutex);
  return g_cv.wait_for(lock, timeout, [] { return g_requested.load(); });
}

}  // namespace tiago::shutdown
