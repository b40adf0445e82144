// The contract every command-line tool keeps: one exit-code table, --help and --version, and
// errors reported as "TOOL: why" on stderr. The README's "Exit codes" table is this one.
#pragma once
#include <cstring>
#include <exception>
#include <iostream>
#include <stdexcept>
#include <string>

#include "fmp/version.hpp"

namespace fmp::host {

// Values from BSD's sysexits.h where one fits, so that shell scripts can tell them apart.
enum ExitCode : int {
  kExitOk = 0,
  kExitBadRow = 1,       // a bad data row; every earlier row has been written
  kExitFailed = 2,       // the job ran and failed: a bus error, an unwritable output, a failed check
  kExitUsage = 64,       // unknown option, stray argument, missing or invalid value
  kExitBadInput = 66,    // an input file that cannot be read or is malformed
  kExitInternal = 70,    // anything else: a bug in the tool
};

// Thrown for what the user typed (exit 64).
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// Thrown for an input file that cannot be read or is malformed (exit 66).
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// Thrown when the job itself fails (exit 2).
struct JobError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Runs a tool's body: answers --help / -h (usage on stdout) and --version before anything
// else, then maps what the body throws to the exit-code table. `body` returns an ExitCode.
template <class Body>
int run_tool(const char* name, const char* usage, int argc, char** argv, Body&& body) {
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
      std::cout << usage;
      return kExitOk;
    }
    if (std::strcmp(argv[i], "--version") == 0) {
      std::cout << name << " (fmp " << fmp::version_string << ")\n";
      return kExitOk;
    }
  }
  try {
    return body();
  } catch (const UsageError& e) {
    std::cerr << name << ": " << e.what() << "\n(" << name << " --help shows the usage)\n";
    return kExitUsage;
  } catch (const InputError& e) {
    std::cerr << name << ": " << e.what() << '\n';
    return kExitBadInput;
  } catch (const JobError& e) {
    std::cerr << name << ": " << e.what() << '\n';
    return kExitFailed;
  } catch (const std::exception& e) {
    std::cerr << name << ": internal error: " << e.what() << '\n';
    return kExitInternal;
  } catch (...) {
    std::cerr << name << ": internal error: unknown exception\n";
    return kExitInternal;
  }
}

}  // namespace fmp::host
