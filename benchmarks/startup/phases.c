// Start-up phases of a command, medians over N launches (benchmarks/startup/README.md):
//   fork + exec + ld.so   fork() in this launcher .. stamps.so's constructor
//   static init           .. main()   (the program's and its static libraries' constructors)
//   main                  .. exit()
//   exit                  .. waitpid() returns (exit handlers, destructors, teardown)
// Usage: phases N STAMPS_SO COMMAND [ARGS...]   (the command's stdout/stderr are discarded)
#define _GNU_SOURCE
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

static double now_ms(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec * 1e3 + (double)t.tv_nsec * 1e-6;
}

static int by_value(const void* a, const void* b) {
  const double x = *(const double*)a, y = *(const double*)b;
  return (x > y) - (x < y);
}

int main(int argc, char** argv) {
  if (argc < 4) {
    fprintf(stderr, "usage: %s N STAMPS_SO COMMAND [ARGS...]\n", argv[0]);
    return 2;
  }
  const int n = atoi(argv[1]);
  if (n < 1) {
    fprintf(stderr, "phases: N must be a positive integer, got '%s'\n", argv[1]);
    return 2;
  }
  double* t = calloc((size_t)n * 5, sizeof *t);
  if (t == NULL) return 1;
  int done = 0;
  for (int r = 0; r < n; ++r) {
    int fds[2];
    if (pipe(fds) != 0) { perror("phases: pipe"); return 1; }
    const double t0 = now_ms();
    const pid_t pid = fork();
    if (pid < 0) { perror("phases: fork"); return 1; }
    if (pid == 0) {
      close(fds[0]);
      const int null = open("/dev/null", O_WRONLY);
      if (null >= 0) { dup2(null, 1); dup2(null, 2); }
      char fd_text[16];
      snprintf(fd_text, sizeof fd_text, "%d", fds[1]);
      setenv("STARTUP_STAMPS_FD", fd_text, 1);
      setenv("LD_PRELOAD", argv[2], 1);
      execvp(argv[3], argv + 3);
      _exit(127);
    }
    close(fds[1]);
    int status = 0;
    waitpid(pid, &status, 0);
    const double t4 = now_ms();
    char line[256] = {0};
    const ssize_t got = read(fds[0], line, sizeof line - 1);
    close(fds[0]);
    double a, b, c;
    if (got <= 0 || sscanf(line, "%lf %lf %lf", &a, &b, &c) != 3) {
      fprintf(stderr, "phases: run %d gave no time stamps (%s %d; 127: not found; is %s a "
              "glibc program and %s loadable?)\n", r + 1,
              WIFEXITED(status) ? "exit status" : "signal",
              WIFEXITED(status) ? WEXITSTATUS(status) : WTERMSIG(status), argv[3], argv[2]);
      continue;
    }
    t[0 * n + done] = a - t0;
    t[1 * n + done] = b - a;
    t[2 * n + done] = c - b;
    t[3 * n + done] = t4 - c;
    t[4 * n + done] = t4 - t0;
    ++done;
  }
  if (done == 0) return 1;
  const char* names[5] = {"fork + exec + ld.so", "static init", "main", "exit", "total"};
  for (int k = 0; k < 5; ++k) {
    qsort(t + k * n, (size_t)done, sizeof *t, by_value);
    printf("%-20s %8.3f ms\n", names[k], t[k * n + done / 2]);
  }
  printf("(medians of %d launches)\n", done);
  free(t);
  return 0;
}
