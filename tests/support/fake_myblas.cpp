// A stand-in for the optional external BLAS that lp_solve asks dlopen for by its bare name,
// libmyBLAS.so (lpsolve_builtin_blas_test): loading it marks the process, so a test can tell
// whether anything loaded it. It defines no BLAS symbol; the mark is all it is for.

#include <cstdlib>

namespace {

struct MarkLoaded {
  MarkLoaded() { setenv("SSCH_FAKE_MYBLAS_LOADED", "1", 1); }
};

const MarkLoaded mark_loaded;

}  // namespace
