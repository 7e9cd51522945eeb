#pragma once
// The one check the options and hostile-input tests share: a call must be refused with an
// rb::Error whose message names what was wrong.

#include <gtest/gtest.h>

#include <functional>
#include <initializer_list>
#include <string>

#include "retractbench/common/error.h"

namespace rb::testing {

// Runs `f`; expects rb::Error whose message holds every one of `needles`. `label` names the
// case in a failure message.
inline void ExpectError(const std::function<void()>& f, std::initializer_list<std::string> needles,
                        const std::string& label) {
  try {
    f();
    ADD_FAILURE() << label << ": accepted";
  } catch (const Error& e) {
    for (const std::string& n : needles) {
      EXPECT_NE(std::string(e.what()).find(n), std::string::npos) << label << ": " << e.what();
    }
  }
}

// One needle, which also labels the case.
inline void ExpectError(const std::function<void()>& f, const std::string& needle) {
  ExpectError(f, {needle}, needle);
}

}  // namespace rb::testing
