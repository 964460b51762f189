// SPDX-License-Identifier: MIT
#include "study_interrupt.hpp"

namespace vibroimpact::cli {

std::atomic<bool> g_study_interrupted{false};

namespace {
extern "C" void on_study_interrupt(int) { g_study_interrupted.store(true); }
}  // namespace

StudyInterruptScope::StudyInterruptScope() {
  g_study_interrupted.store(false);
  struct sigaction sa {};
  sa.sa_handler = on_study_interrupt;
  sa.sa_flags = SA_RESETHAND;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &previous_int_);
  sigaction(SIGTERM, &sa, &previous_term_);
}

StudyInterruptScope::~StudyInterruptScope() {
  sigaction(SIGINT, &previous_int_, nullptr);
  sigaction(SIGTERM, &previous_term_, nullptr);
}

}  // namespace vibroimpact::cli
