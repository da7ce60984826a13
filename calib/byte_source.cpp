#include <cerrno>

#include "calib/detail/byte_source.hpp"
#include "core/error.hpp"

namespace bodytwin::calib::detail {

FileSource::FileSource(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "rb");
  if (!file_) throw InputError(path + ": cannot open (" + std::strerror(errno) + ")");
  if (fseeko(file_, 0, SEEK_END) != 0) {
    std::fclose(file_);
    throw InputError(path + ": cannot determine the file size (not a regular file?)");
  }
  size_ = static_cast<std::uint64_t>(ftello(file_));
  position_ = size_;
}

FileSource::~FileSource() {
  if (file_) std::fclose(file_);
}

void FileSource::read(std::uint64_t offset, std::size_t n, unsigned char* dst) {
  if (offset != position_ && fseeko(file_, static_cast<off_t>(offset), SEEK_SET) != 0)
    throw ParseError(path_, "cannot seek to byte " + std::to_string(offset));
  if (std::fread(dst, 1, n, file_) != n) throw ParseError(path_, "read failed at byte " + std::to_string(offset));
  position_ = offset + n;
}

}  // namespace bodytwin::calib::detail
