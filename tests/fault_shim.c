// A disk that fails on cue, for the fault tests (test_faults.cpp): preloaded into the real bdem
// binary (LD_PRELOAD), it counts every call that changes a file under one folder -- opening for
// writing, write, pwrite, fsync, close of a written file, rename, link, mkdir -- and fails the
// K-th of them with ENOSPC or EIO, as a full or broken disk would. The real calls are reached
// through dlsym(RTLD_NEXT), which also finds AddressSanitizer's interceptors under the debug
// preset.
//
//   BDEM_FAULT_DIR    absolute folder whose files (and itself) are watched
//   BDEM_FAULT_AT     K >= 1: the call that fails (0 or unset: none fails, calls are only counted)
//   BDEM_FAULT_ERRNO  ENOSPC (default) or EIO
//   BDEM_FAULT_COUNT  file to which the number of watched calls is written at exit
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/uio.h>
#include <unistd.h>

static long calls = 0;
static __thread int inside = 0; // the shim's own calls (readlink, the count file) are not watched

static const char* watched_dir(void) {
  const char* d = getenv("BDEM_FAULT_DIR");
  return d && d[0] == '/' ? d : NULL;
}

static int under(const char* path) {
  const char* d = watched_dir();
  if (!d || !path) return 0;
  const size_t n = strlen(d);
  return strncmp(path, d, n) == 0 && (path[n] == '\0' || path[n] == '/');
}

// `path` made absolute against the folder of `dirfd` (AT_FDCWD: the working folder).
static int absolute(int dirfd, const char* path, char* out, size_t size) {
  if (!path) return 0;
  if (path[0] == '/') {
    snprintf(out, size, "%s", path);
    return 1;
  }
  char base[PATH_MAX];
  if (dirfd == AT_FDCWD) {
    if (!getcwd(base, sizeof base)) return 0;
  } else {
    char link[64];
    snprintf(link, sizeof link, "/proc/self/fd/%d", dirfd);
    const ssize_t n = readlink(link, base, sizeof base - 1);
    if (n < 0) return 0;
    base[n] = '\0';
  }
  snprintf(out, size, "%s/%s", base, path);
  return 1;
}

static int path_watched(int dirfd, const char* path) {
  char abs[2 * PATH_MAX];
  return absolute(dirfd, path, abs, sizeof abs) && under(abs);
}

static int fd_watched(int fd) {
  char link[64], path[PATH_MAX];
  snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
  const ssize_t n = readlink(link, path, sizeof path - 1);
  if (n < 0) return 0;
  path[n] = '\0';
  return under(path);
}

// Counts a watched call; true when it is the one to fail (errno is then set).
static int fail_now(int watched, const char* op, const char* what) {
  if (!watched) return 0;
  ++calls;
  const char* at = getenv("BDEM_FAULT_AT");
  if (!at || atol(at) != calls) return 0;
  const char* e = getenv("BDEM_FAULT_ERRNO");
  const int err = e && strcmp(e, "EIO") == 0 ? EIO : ENOSPC;
  fprintf(stderr, "fault_shim: call %ld (%s %s) fails with %s\n", calls, op, what ? what : "",
          strerror(err));
  errno = err;
  return 1;
}

#define REAL(ret, name, ...)                                                                       \
  static ret (*real_##name)(__VA_ARGS__);                                                          \
  if (!real_##name) real_##name = (ret(*)(__VA_ARGS__))dlsym(RTLD_NEXT, #name)

static int writes(int flags) {
  return (flags & O_ACCMODE) != O_RDONLY || (flags & (O_CREAT | O_TRUNC));
}

static int watch_open(int dirfd, const char* path, int flags) {
  if (inside || !writes(flags)) return 0;
  inside = 1;
  const int w = path_watched(dirfd, path);
  inside = 0;
  return fail_now(w, "open", path);
}

static int watch_fd(int fd, const char* op) {
  if (inside) return 0;
  inside = 1;
  const int w = fd_watched(fd);
  inside = 0;
  return fail_now(w, op, "");
}

static int watch_paths(int d1, const char* p1, int d2, const char* p2, const char* op) {
  if (inside) return 0;
  inside = 1;
  const int w = path_watched(d1, p1) || (p2 && path_watched(d2, p2));
  inside = 0;
  return fail_now(w, op, p2 ? p2 : p1);
}

#define OPEN_LIKE(name, dirfd_expr, ...)                                                           \
  int name(__VA_ARGS__, int flags, ...) {                                                          \
    mode_t mode = 0;                                                                               \
    if (flags & (O_CREAT | O_TMPFILE)) {                                                           \
      va_list ap;                                                                                  \
      va_start(ap, flags);                                                                         \
      mode = va_arg(ap, mode_t);                                                                   \
      va_end(ap);                                                                                  \
    }                                                                                              \
    if (watch_open(dirfd_expr, path, flags)) return -1;                                            \
    REAL(int, name, __VA_ARGS__, int, ...);                                                        \
    return real_##name(OPEN_ARGS_##name, flags, mode);                                             \
  }

#define OPEN_ARGS_open path
#define OPEN_ARGS_open64 path
#define OPEN_ARGS_openat dirfd, path
#define OPEN_ARGS_openat64 dirfd, path
OPEN_LIKE(open, AT_FDCWD, const char* path)
OPEN_LIKE(open64, AT_FDCWD, const char* path)
OPEN_LIKE(openat, dirfd, int dirfd, const char* path)
OPEN_LIKE(openat64, dirfd, int dirfd, const char* path)

int creat(const char* path, mode_t mode) {
  return open(path, O_CREAT | O_WRONLY | O_TRUNC, mode);
}
int creat64(const char* path, mode_t mode) {
  return open64(path, O_CREAT | O_WRONLY | O_TRUNC, mode);
}

ssize_t write(int fd, const void* buf, size_t n) {
  if (watch_fd(fd, "write")) return -1;
  REAL(ssize_t, write, int, const void*, size_t);
  return real_write(fd, buf, n);
}

ssize_t writev(int fd, const struct iovec* iov, int count) {
  if (watch_fd(fd, "writev")) return -1;
  REAL(ssize_t, writev, int, const struct iovec*, int);
  return real_writev(fd, iov, count);
}

ssize_t pwrite(int fd, const void* buf, size_t n, off_t at) {
  if (watch_fd(fd, "pwrite")) return -1;
  REAL(ssize_t, pwrite, int, const void*, size_t, off_t);
  return real_pwrite(fd, buf, n, at);
}

ssize_t pwrite64(int fd, const void* buf, size_t n, off_t at) {
  if (watch_fd(fd, "pwrite64")) return -1;
  REAL(ssize_t, pwrite64, int, const void*, size_t, off_t);
  return real_pwrite64(fd, buf, n, at);
}

int fsync(int fd) {
  if (watch_fd(fd, "fsync")) return -1;
  REAL(int, fsync, int);
  return real_fsync(fd);
}

int fdatasync(int fd) {
  if (watch_fd(fd, "fdatasync")) return -1;
  REAL(int, fdatasync, int);
  return real_fdatasync(fd);
}

// Only a file open for writing can lose data at close (NFS reports failed writes there); the
// descriptor is closed either way, as Linux does.
int close(int fd) {
  REAL(int, close, int);
  const int flags = fcntl(fd, F_GETFL);
  const int failing = flags >= 0 && (flags & O_ACCMODE) != O_RDONLY && watch_fd(fd, "close");
  const int err = errno;
  const int rc = real_close(fd);
  if (failing) {
    errno = err;
    return -1;
  }
  return rc;
}

int rename(const char* from, const char* to) {
  if (watch_paths(AT_FDCWD, from, AT_FDCWD, to, "rename")) return -1;
  REAL(int, rename, const char*, const char*);
  return real_rename(from, to);
}

int renameat(int d1, const char* from, int d2, const char* to) {
  if (watch_paths(d1, from, d2, to, "renameat")) return -1;
  REAL(int, renameat, int, const char*, int, const char*);
  return real_renameat(d1, from, d2, to);
}

int link(const char* from, const char* to) {
  if (watch_paths(AT_FDCWD, from, AT_FDCWD, to, "link")) return -1;
  REAL(int, link, const char*, const char*);
  return real_link(from, to);
}

int mkdir(const char* path, mode_t mode) {
  if (watch_paths(AT_FDCWD, path, AT_FDCWD, NULL, "mkdir")) return -1;
  REAL(int, mkdir, const char*, mode_t);
  return real_mkdir(path, mode);
}

__attribute__((destructor)) static void report_count(void) {
  const char* f = getenv("BDEM_FAULT_COUNT");
  if (!f) return;
  inside = 1;
  FILE* out = fopen(f, "w");
  if (out) {
    fprintf(out, "%ld\n", calls);
    fclose(out);
  }
}
