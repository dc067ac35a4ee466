#include "ChildProcess.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace gatuntest
{

long HighWaterKiB()
{
  FILE* f = std::fopen("/proc/self/status", "r");
  if (!f)
  {
    return -1;
  }
  char line[256];
  long kib = -1;
  while (std::fgets(line, sizeof line, f))
  {
    if (std::strncmp(line, "VmHWM:", 6) == 0)
    {
      kib = std::atol(line + 6);
    }
  }
  std::fclose(f);
  return kib;
}

std::string SelfPath()
{
  char path[4096];
  const ssize_t len = readlink("/proc/self/exe", path, sizeof path - 1);
  path[std::max<ssize_t>(0, len)] = 0;
  return path;
}

ChildRun RunChild(const std::vector<std::string>& args)
{
  ChildRun r;
  int fds[2];
  if (pipe(fds) != 0)
  {
    r.Error = "pipe failed";
    return r;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], 1);
  posix_spawn_file_actions_addclose(&actions, fds[0]);
  std::vector<std::string> words = args;
  std::vector<char*> argv;
  for (std::string& w : words)
  {
    argv.push_back(&w[0]);
  }
  argv.push_back(nullptr);
  pid_t pid;
  // posix_spawn (vfork-like in glibc) gives the child no copy of this (large) process, so its
  // VmHWM is its own.
  const int rc = posix_spawn(&pid, words[0].c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[1]);
  if (rc != 0)
  {
    close(fds[0]);
    r.Error = "posix_spawn failed";
    return r;
  }
  r.Started = true;
  char buf[4096];
  ssize_t n;
  while ((n = read(fds[0], buf, sizeof buf)) > 0)
  {
    r.Output.append(buf, size_t(n));
  }
  close(fds[0]);
  waitpid(pid, &r.Status, 0);
  r.ExitedZero = WIFEXITED(r.Status) && WEXITSTATUS(r.Status) == 0;
  return r;
}

} // namespace gatuntest
