// The `opshock` command: subcommands registered in one list below, each defined in its own
// file. It turns flags and files into options, calls the library and reports; exit status 0
// on success, 1 on a runtime failure, 2 on a bad configuration or bad usage.

#include "core/config_error.hpp"
#include "tools/cli_options.hpp"
#include "tools/command_line.hpp"
#include "tools/heap_reuse.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <iostream>
#include <set>
#include <string>
#include <vector>

#ifdef OPSHOCK_WITH_MPI
#include <mpi.h>
#endif

#ifndef OPSHOCK_VERSION
#define OPSHOCK_VERSION "unknown"
#endif
#ifndef OPSHOCK_GIT_COMMIT
#define OPSHOCK_GIT_COMMIT "unknown"
#endif
#ifndef OPSHOCK_BUILD_TYPE
#define OPSHOCK_BUILD_TYPE "unknown"
#endif

namespace {

using opshock::cli::Command;

// The BLAS libraries this process has loaded (UMFPACK's and CHOLMOD's dense kernels), as the
// files they resolve to: on Debian libblas.so.3 is an alternative (the reference BLAS,
// OpenBLAS serial or pthread, BLIS, ...), so the linked name alone does not say which runs.
std::string loaded_blas() {
  std::ifstream maps("/proc/self/maps");
  std::set<std::string> files;
  std::string line;
  while (std::getline(maps, line)) {
    const auto slash = line.find('/');
    if (slash == std::string::npos) continue;
    const std::string path = line.substr(slash);
    const std::string name = path.substr(path.rfind('/') + 1);
    if (name.rfind("libblas", 0) == 0 || name.rfind("libopenblas", 0) == 0 ||
        name.rfind("libblis", 0) == 0 || name.rfind("libmkl", 0) == 0)
      files.insert(path);
  }
  if (!maps.is_open()) return "unknown (no /proc/self/maps)";
  if (files.empty()) return "none loaded";
  std::string text;
  for (const std::string& f : files) {
    std::string kind;
    if (f.find("openblas") != std::string::npos)
      kind = f.find("pthread") != std::string::npos ? "OpenBLAS, threaded"
             : f.find("serial") != std::string::npos ? "OpenBLAS, serial"
                                                     : "OpenBLAS";
    else if (f.find("blis") != std::string::npos) kind = "BLIS";
    else if (f.find("mkl") != std::string::npos) kind = "MKL";
    else if (f.find("/blas/") != std::string::npos) kind = "the reference BLAS";
    text += (text.empty() ? "" : ", ") + f + (kind.empty() ? "" : " (" + kind + ")");
  }
  return text;
}

std::string mpi_text() {
#ifdef OPSHOCK_WITH_MPI
  char library[MPI_MAX_LIBRARY_VERSION_STRING] = {};
  int length = 0;
  MPI_Get_library_version(library, &length);  // allowed before MPI_Init
  std::string name(library, static_cast<std::size_t>(length));
  name = name.substr(0, name.find_first_of(",\n"));
  return "yes (" + name + ", MPI " + std::to_string(MPI_VERSION) + "." +
         std::to_string(MPI_SUBVERSION) + ")";
#else
  return "no (built without MPI: studies run locally only)";
#endif
}

std::string version_text() {
  return std::string("opshock ") + OPSHOCK_VERSION + "\ncommit: " + OPSHOCK_GIT_COMMIT +
         "\nbuild type: " + OPSHOCK_BUILD_TYPE + "\nBLAS: " + loaded_blas() +
         "\nMPI: " + mpi_text();
}

// Standard output's last writes, checked: a full disk or a closed pipe is a failure, not a
// silently truncated result.
int check_standard_output(const Command& command, int status) {
  std::cout.flush();
  if (std::fflush(stdout) == 0 && std::cout) return status;
  std::cerr << "opshock " << command.app->get_name()
            << ": error: cannot write standard output (" << std::strerror(errno) << ")\n";
  return opshock::cli::kExitFailure;
}

int run_reporting_errors(const Command& command) {
  try {
    return check_standard_output(command, command.run());
  } catch (const opshock::ConfigError& error) {
    std::cerr << "opshock " << command.app->get_name() << ": configuration error: "
              << error.what() << "\n";
    return opshock::cli::kExitBadInput;
  } catch (const std::exception& error) {
    std::cerr << "opshock " << command.app->get_name() << ": error: " << error.what() << "\n";
    return opshock::cli::kExitFailure;
  }
}

}  // namespace

int main(int argc, char** argv) {
  opshock::cli::prepare_standard_streams();
  // Freed factorizations stay in the heap for the next one (tools/heap_reuse.hpp); a C
  // library that refuses costs time, not results.
  (void)opshock::keep_freed_heap_memory();
  CLI::App app{"opshock: operational-shock simulation of a hard-disk drive (air bearing, "
               "slider, suspension and disk in one Newton system per time step)"};
  app.set_version_flag("--version", version_text,
                       "print the version, the git commit, the build type, the BLAS in use and "
                       "whether MPI is in, and exit");
  const std::vector<Command> commands = opshock::cli::add_commands(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    const int status = app.exit(error);  // prints help, the version, or the usage error
    return status == 0 ? opshock::cli::kExitSuccess : opshock::cli::kExitBadInput;
  }
  if (const Command* command = opshock::cli::parsed_command(commands))
    return run_reporting_errors(*command);
  return opshock::cli::kExitBadInput;  // unreachable: require_subcommand(1)
}
