#pragma once
// User-facing errors. Everything a user can get wrong (a file, a scene, an option) is reported by throwing
// one of these; the command line catches them, prints the message and exits with status 1. Internal
// invariants use assertions in debug builds only.
#include <cstdint>
#include <stdexcept>
#include <string>

namespace ugvr {

// Bad input of any kind: the message is complete and ready to print ("file: byte 12: what was expected").
class InputError : public std::runtime_error {
public:
    explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

// Bad command-line usage (unknown option, value out of range).
class UsageError : public std::runtime_error {
public:
    explicit UsageError(const std::string& message) : std::runtime_error(message) {}
};

// Helpers that build the conventional "file: position: message" text.
[[nodiscard]] inline InputError errorAtByte(const std::string& file, std::uint64_t byte, const std::string& what) {
    return InputError(file + ": byte " + std::to_string(byte) + ": " + what);
}
[[nodiscard]] inline InputError errorAtLine(const std::string& file, std::uint64_t line, const std::string& what) {
    return InputError(file + ": line " + std::to_string(line) + ": " + what);
}
[[nodiscard]] inline InputError errorInFile(const std::string& file, const std::string& what) {
    return InputError(file + ": " + what);
}

} // namespace ugvr
