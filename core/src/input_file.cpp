#include "ssch/input_file.hpp"

#include <fstream>
#include <iterator>
#include <system_error>

#include "ssch/ssch.hpp"

namespace ssch {

std::uint64_t checkInputFile(const std::filesystem::path& file, std::uint64_t max_bytes) {
  const std::string source = file.string();
  std::error_code error;
  const auto status = std::filesystem::status(file, error);
  if (error || !std::filesystem::exists(status)) throw InputError(source + ": no such file");
  if (!std::filesystem::is_regular_file(status)) throw InputError(source + ": not a regular file");
  const std::uintmax_t size = std::filesystem::file_size(file, error);
  if (error) throw InputError(source + ": cannot read the file (" + error.message() + ")");
  if (size > max_bytes) {
    throw InputError(source + ": the file is larger than " + std::to_string(max_bytes >> 20) +
                     " MiB");
  }
  return size;
}

std::string readInputFile(const std::filesystem::path& file, std::uint64_t max_bytes) {
  checkInputFile(file, max_bytes);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string() + ": cannot open the file");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(file.string() + ": cannot read the file");
  return text;
}

}  // namespace ssch
