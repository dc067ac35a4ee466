// Gatun benchmarks: measuring in a fresh child process (posix_spawn + exec of this program), so
// that the child's peak resident set belongs to its measurement alone.
//
// The peak is the child's VmHWM (/proc/self/status: the RSS high-water mark of its own address
// space), read by the child at its end and printed for the parent. getrusage's ru_maxrss is not
// used: Linux carries the parent's high-water mark into a vfork/posix_spawn child across exec, so
// it would report the parent.
#pragma once

#include <string>
#include <vector>

namespace gatuntest
{

/// VmHWM of this process in KiB (the peak resident set of its address space); -1 if unknown.
long HighWaterKiB();

/// This program's path (/proc/self/exe); empty if it cannot be read.
std::string SelfPath();

/// How a child run by RunChild went.
struct ChildRun
{
  bool Started = false;    // the pipe and posix_spawn succeeded
  std::string Error;       // why not: "pipe failed" or "posix_spawn failed"
  std::string Output;      // everything the child wrote to its standard output
  int Status = 0;          // its status as waitpid reports it
  bool ExitedZero = false; // it exited normally with status 0
};

/// Runs the program args[0] with the arguments `args` (args[0] included, as argv[0]) and this
/// process's environment, reads its standard output to the end and waits for it.
ChildRun RunChild(const std::vector<std::string>& args);

} // namespace gatuntest
