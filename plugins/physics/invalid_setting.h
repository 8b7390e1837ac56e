#pragma once

// An error in a simulation's settings that names the scene key responsible, so that the
// plugin's factory can report it at that key's file:line:column (Properties::error) while the
// checks themselves stay beside the physics they protect.

#include <engine/error.h>

#include <string>

namespace physics {

class InvalidSetting : public engine::Error {
public:
    InvalidSetting(std::string key, const std::string& message) : engine::Error(message), key_(std::move(key)) {}
    const std::string& key() const { return key_; }

private:
    std::string key_;
};

}  // namespace physics
