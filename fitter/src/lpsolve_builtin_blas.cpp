// lp_solve keeps its built-in BLAS: the one library lp_solve asks dlopen for on every LP is
// refused at once. The link wraps lp_solve's dlopen calls (`--wrap=dlopen`, fitter/CMakeLists.txt),
// so this file defines the symbol the linker routes them to.
//
// Why. Debian's lp_solve 5.5 is built with libBLAS 2 (lp_lib.h, libnameBLAS "myBLAS"): every
// make_lp() tries dlopen("libmyBLAS.so") for an optional external BLAS, and falls back to its
// built-in one when that fails, as it always does on Debian. The SLP makes one LP per iteration,
// so each iteration paid for a search of the library path (5 failed openat, then ld.so.cache)
// under the dynamic loader's global lock, which also serialises the fitting threads. Worse, a
// libmyBLAS.so on a user's library path would be loaded:
// - one without every BLAS symbol crashes lp_solve: load_BLAS falls back to the built-in BLAS
//   but leaves the function pointers that dlsym set to null (lpsolve_builtin_blas_test, linked
//   without the wrap, dies of SIGSEGV in its first solve);
// - a complete one silently replaces lp_solve's arithmetic, and with it the bit-identical fits.
// Refusing the name keeps what lp_solve does on a machine without that file, without the search.
//
// lp_solve is a static archive, so its dlopen calls are part of our own link and the wrap applies
// to them; shared libraries (assimp, CGAL's, libc's own) keep the real dlopen. Every other name is
// passed on unchanged. A refused call leaves dlerror() as it was: lp_solve does not read it.

#include <cstring>

namespace {

/// The file lp_solve's load_BLAS("myBLAS") asks for (it adds "lib" and ".so" to the name).
constexpr const char* kLpSolveExternalBlas = "libmyBLAS.so";

}  // namespace

extern "C" {

// The linker's names under --wrap=dlopen: references to dlopen in the wrapped objects go to
// __wrap_dlopen, and __real_dlopen is the real dlopen.
void* __real_dlopen(const char* file, int mode);
void* __wrap_dlopen(const char* file, int mode);

void* __wrap_dlopen(const char* file, int mode) {
  if (file != nullptr && std::strcmp(file, kLpSolveExternalBlas) == 0) return nullptr;
  return __real_dlopen(file, mode);
}

}  // extern "C"
