// Preloaded into the measured process by phases.c: CLOCK_MONOTONIC at this library's
// constructor (after the dynamic loader, before the program's own static initialisation),
// at main() and at exit(), written as one line to the file descriptor named by
// STARTUP_STAMPS_FD. main() is reached by interposing __libc_start_main (glibc); a program
// that ends by _exit() or _Exit() without exit() (delaylmi's release build, cli/main.cpp) by
// interposing those two.
#define _GNU_SOURCE
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include <unistd.h>

static double now_ms(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec * 1e3 + (double)t.tv_nsec * 1e-6;
}

static double t_ctor, t_main;
static int (*real_main)(int, char**, char**);

__attribute__((constructor(101))) static void stamp_ctor(void) { t_ctor = now_ms(); }

static int stamped;  // written once, by whichever way out comes first

static void stamp_exit(void) {
  if (stamped) return;
  stamped = 1;
  const double t_exit = now_ms();
  const char* fd_text = getenv("STARTUP_STAMPS_FD");
  if (fd_text == NULL) return;
  char line[128];
  const int n = snprintf(line, sizeof line, "%.6f %.6f %.6f\n", t_ctor, t_main, t_exit);
  if (n > 0) (void)!write(atoi(fd_text), line, (size_t)n);
}

static int stamped_main(int argc, char** argv, char** envp) {
  t_main = now_ms();
  atexit(stamp_exit);
  return real_main(argc, argv, envp);
}

typedef int (*start_main_fn)(int (*)(int, char**, char**), int, char**, void (*)(void),
                             void (*)(void), void (*)(void), void*);

int __libc_start_main(int (*main)(int, char**, char**), int argc, char** argv,
                      void (*init)(void), void (*fini)(void), void (*rtld_fini)(void),
                      void* stack_end) {
  start_main_fn real = (start_main_fn)dlsym(RTLD_NEXT, "__libc_start_main");
  real_main = main;
  return real(stamped_main, argc, argv, init, fini, rtld_fini, stack_end);
}

typedef void (*exit_fn)(int);

void _exit(int status) {
  stamp_exit();
  ((exit_fn)dlsym(RTLD_NEXT, "_exit"))(status);
  __builtin_unreachable();
}

void _Exit(int status) {
  stamp_exit();
  ((exit_fn)dlsym(RTLD_NEXT, "_Exit"))(status);
  __builtin_unreachable();
}
