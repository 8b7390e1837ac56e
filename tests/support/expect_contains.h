#pragma once

// EXPECT_CONTAINS(haystack, needle): a GoogleTest expectation that the text `haystack` contains
// `needle`, printing the whole text when it does not. Evaluates `haystack` once: it is often a
// call that loads a file.

#include <gtest/gtest.h>

#include <string>

#define EXPECT_CONTAINS(haystack, needle)                                              \
    do {                                                                               \
        const std::string text_ = (haystack);                                          \
        EXPECT_NE(text_.find(needle), std::string::npos) << "in: " << text_;           \
    } while (false)
