// CLI11 validators for output options: the location is checked (created, written once) while
// the options are parsed, before any simulation, fit or training runs.
#include "commands/commands.h"
#include "retractbench/common/atomic_file.h"
#include "retractbench/common/error.h"

namespace rb {

CLI::Validator WritableDirectory() {
  return CLI::Validator(
      [](std::string& value) {
        try {
          CheckWritableDirectory(value, "folder");
        } catch (const Error& e) {
          return std::string(e.what());
        }
        return std::string();
      },
      "WRITABLE FOLDER");
}

CLI::Validator WritableFile() {
  return CLI::Validator(
      [](std::string& value) {
        try {
          CheckWritableFile(value, "file");
        } catch (const Error& e) {
          return std::string(e.what());
        }
        return std::string();
      },
      "WRITABLE FILE");
}

}  // namespace rb
