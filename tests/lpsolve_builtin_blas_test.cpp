// lp_solve, linked the project's way (the ssch_lpsolve target), keeps its built-in BLAS and never
// loads the external one it asks dlopen for on every make_lp (fitter/src/lpsolve_builtin_blas.cpp).
// The test puts a libmyBLAS.so on the executable's own library path (its RPATH), where the
// real dlopen finds it, and checks that lp_solve still does not load it. Without the wrap, lp_solve
// loads the fake, finds none of its BLAS symbols, and the first solve dies of SIGSEGV.

#include <dlfcn.h>
#include <gtest/gtest.h>
#include <lpsolve/lp_lib.h>

#include <cstdlib>
#include <memory>

extern "C" void* __real_dlopen(const char* file, int mode);  // the real dlopen under --wrap

namespace {

constexpr const char* kExternalBlas = "libmyBLAS.so";
constexpr const char* kLoadedMark = "SSCH_FAKE_MYBLAS_LOADED";  // set by the fake's constructor

struct LpDeleter {
  void operator()(lprec* lp) const { delete_lp(lp); }
};

/// max x + y subject to x + 2y <= 4 and 3x + y <= 6, x, y >= 0: the optimum is (1.6, 1.2).
void solveSmallLpAndExpectItsOptimum() {
  std::unique_ptr<lprec, LpDeleter> lp(make_lp(0, 2));
  ASSERT_NE(lp, nullptr);
  set_verbose(lp.get(), NEUTRAL);
  double objective[] = {0.0, 1.0, 1.0};  // lp_solve rows are 1-based
  ASSERT_TRUE(set_obj_fn(lp.get(), objective));
  set_maxim(lp.get());
  double first[] = {0.0, 1.0, 2.0};
  double second[] = {0.0, 3.0, 1.0};
  ASSERT_TRUE(add_constraint(lp.get(), first, LE, 4.0));
  ASSERT_TRUE(add_constraint(lp.get(), second, LE, 6.0));
  ASSERT_EQ(solve(lp.get()), OPTIMAL);
  double x[2] = {};
  ASSERT_TRUE(get_variables(lp.get(), x));
  EXPECT_NEAR(x[0], 1.6, 1e-12);
  EXPECT_NEAR(x[1], 1.2, 1e-12);
}

TEST(LpSolveBuiltinBlas, AnExternalBlasOnTheLibraryPathIsNotLoaded) {
  ASSERT_EQ(std::getenv(kLoadedMark), nullptr) << "the fake BLAS was loaded before the test";
  for (int i = 0; i < 3; ++i) solveSmallLpAndExpectItsOptimum();
  EXPECT_EQ(std::getenv(kLoadedMark), nullptr) << "lp_solve loaded " << kExternalBlas;

  // The control: the file is there to be found, so the check above is not vacuous.
  void* found = __real_dlopen(kExternalBlas, RTLD_NOW | RTLD_LOCAL);
  ASSERT_NE(found, nullptr) << "the fake " << kExternalBlas
                            << " is not on the test's RPATH: " << dlerror();
  EXPECT_NE(std::getenv(kLoadedMark), nullptr);
  dlclose(found);
  unsetenv(kLoadedMark);
}

TEST(LpSolveBuiltinBlas, OnlyThatOneNameIsRefused) {
  EXPECT_EQ(dlopen(kExternalBlas, RTLD_NOW | RTLD_LOCAL), nullptr);
  EXPECT_EQ(std::getenv(kLoadedMark), nullptr);

  void* libm = dlopen("libm.so.6", RTLD_NOW | RTLD_LOCAL);
  ASSERT_NE(libm, nullptr) << dlerror();
  EXPECT_NE(dlsym(libm, "cos"), nullptr);
  dlclose(libm);
}

}  // namespace
