/* LD_PRELOAD shim for Debian 12's user-mode-linux (6.1) on hosts with a large XSAVE area
 * (AVX-512, AMX).
 *
 * UML 6.1 saves and restores a guest thread's FP state with PTRACE_GETREGSET/SETREGSET
 * (NT_X86_XSTATE) using a fixed 832-byte buffer (legacy + header + YMM). Since Linux 5.x the
 * host kernel's xstateregs_set() rejects any SETREGSET whose length differs from the task's
 * full user xstate size (2696 bytes with AVX-512) with EFAULT, so the first context restore
 * kills init ("userspace - ptrace set fp regs failed, errno = 14").
 *
 * This shim intercepts only that call: it reads the tracee's full xstate, overlays the bytes
 * UML supplied (which start with the legacy area and the XSAVE header UML read back itself),
 * and writes the full-size buffer. Components UML does not know about (ZMM, opmask, PKRU) keep
 * the values already in the host stub process. Every other ptrace call passes through.
 * Build: cc -O2 -shared -fPIC -o uml_xstate_shim.so uml_xstate_shim.c -ldl
 */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <stdarg.h>
#include <string.h>
#include <sys/ptrace.h>
#include <sys/syscall.h>
#include <sys/types.h>
#include <sys/uio.h>
#include <unistd.h>

#ifndef NT_X86_XSTATE
#define NT_X86_XSTATE 0x202
#endif

static long raw_ptrace(long req, long pid, void* addr, void* data) {
  return syscall(SYS_ptrace, req, pid, addr, data);
}

long ptrace(enum __ptrace_request request, ...) {
  va_list ap;
  va_start(ap, request);
  pid_t pid = va_arg(ap, pid_t);
  void* addr = va_arg(ap, void*);
  void* data = va_arg(ap, void*);
  va_end(ap);

  long req = (long)request;
  if (req == PTRACE_PEEKTEXT || req == PTRACE_PEEKDATA || req == PTRACE_PEEKUSER) {
    /* glibc semantics: the peeked word is the return value. */
    long word = 0;
    long rc = raw_ptrace(req, pid, addr, &word);
    if (rc < 0) return -1;
    errno = 0;
    return word;
  }
  if (req == PTRACE_SETREGSET && (long)addr == NT_X86_XSTATE && data != NULL) {
    struct iovec* in = (struct iovec*)data;
    /* 16 KiB covers every xstate layout up to AMX tile data (~11 KiB). */
    static __thread unsigned char full[16384] __attribute__((aligned(64)));
    struct iovec cur = {full, sizeof full};
    if (raw_ptrace(PTRACE_GETREGSET, pid, addr, &cur) == 0 && cur.iov_len > in->iov_len) {
      memcpy(full, in->iov_base, in->iov_len);
      long rc = raw_ptrace(PTRACE_SETREGSET, pid, addr, &cur);
      return rc < 0 ? -1 : rc;
    }
  }
  long rc = raw_ptrace(req, pid, addr, data);
  return rc < 0 ? -1 : rc;
}
