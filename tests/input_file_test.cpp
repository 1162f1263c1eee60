// Tests of checkInputFile and readInputFile (input_file.hpp): a regular file reads back byte for
// byte; a missing path, a directory, a FIFO and a character device are refused by name before
// anything is read (a FIFO would block, /dev/zero would never end), and so is a file over the
// limit.
#include "ssch/input_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <chrono>
#include <string>

#include "ssch/ssch.hpp"
#include "support/input_error.hpp"
#include "support/scratch_dir.hpp"

namespace ssch {
namespace {

TEST(InputFile, ARegularFileReadsBackWhole) {
  const test::ScratchDir dir("input_file");
  std::string bytes(70'000, '\0');
  for (std::size_t k = 0; k < bytes.size(); ++k) bytes[k] = static_cast<char>(k * 131 % 256);
  const auto file = dir.write("data.bin", bytes);
  EXPECT_EQ(readInputFile(file, bytes.size()), bytes);
  EXPECT_EQ(checkInputFile(file, bytes.size()), bytes.size());
  EXPECT_EQ(readInputFile(dir.write("empty.csv", ""), 10), "");
}

TEST(InputFile, WhatIsNotARegularFileIsRefusedByName) {
  const test::ScratchDir dir("input_file_kinds");
  const auto missing = dir / "missing.json";
  EXPECT_EQ(test::inputErrorOf([&] { readInputFile(missing, 1 << 20); }),
            missing.string() + ": no such file");
  EXPECT_EQ(test::inputErrorOf([&] { readInputFile(dir.path(), 1 << 20); }),
            dir.path().string() + ": not a regular file");
  EXPECT_EQ(test::inputErrorOf([&] { readInputFile("/dev/zero", 1 << 20); }),
            "/dev/zero: not a regular file");
  const auto fifo = dir / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(test::inputErrorOf([&] { readInputFile(fifo, 1 << 20); }),
            fifo.string() + ": not a regular file");
  // Refused without opening: opening a FIFO with no writer blocks.
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 10.0);
}

TEST(InputFile, AFileOverTheLimitIsRefused) {
  const test::ScratchDir dir("input_file_limit");
  const auto file = dir.write("big.csv", std::string((1 << 20) + 1, 'x'));
  EXPECT_EQ(test::inputErrorOf([&] { readInputFile(file, 1 << 20); }),
            file.string() + ": the file is larger than 1 MiB");
  EXPECT_EQ(readInputFile(file, (1 << 20) + 1).size(), (1u << 20) + 1);
}

}  // namespace
}  // namespace ssch
