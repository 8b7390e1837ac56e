#pragma once

// Symbols of the engine core library that plugins and applications may use.
// The library builds with hidden visibility; only what is marked ENGINE_API is exported.
#define ENGINE_API __attribute__((visibility("default")))
