#pragma once
#include <gtest/gtest.h>

#include <functional>
#include <initializer_list>
#include <string>

// Runs `f`, expects it to throw, and checks that the message contains each part.
template <class E = std::exception>
void expectErrorContaining(const std::function<void()>& f,
                           std::initializer_list<std::string> parts) {
  try {
    f();
  } catch (const E& e) {
    const std::string msg = e.what();
    for (const auto& p : parts)
      EXPECT_NE(msg.find(p), std::string::npos) << "message lacks '" << p << "':\n" << msg;
    return;
  }
  ADD_FAILURE() << "no exception thrown";
}
