#pragma once
/// \file
/// Internal: random-access bytes from a file (read in chunks, never whole) or
/// from memory, so the C3D reader streams large files with bounded memory.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>

namespace bodytwin::calib::detail {

class ByteSource {
 public:
  virtual ~ByteSource() = default;
  virtual std::uint64_t size() const = 0;
  /// Copies [offset, offset + n) to dst; the caller keeps it within size().
  virtual void read(std::uint64_t offset, std::size_t n, unsigned char* dst) = 0;
};

class MemorySource final : public ByteSource {
 public:
  MemorySource(const void* data, std::size_t size) : data_(static_cast<const unsigned char*>(data)), size_(size) {}
  std::uint64_t size() const override { return size_; }
  void read(std::uint64_t offset, std::size_t n, unsigned char* dst) override {
    if (n) std::memcpy(dst, data_ + offset, n);
  }

 private:
  const unsigned char* data_;
  std::size_t size_;
};

/// Throws InputError if `path` cannot be opened, ParseError if a read fails.
class FileSource final : public ByteSource {
 public:
  explicit FileSource(const std::string& path);
  ~FileSource() override;
  FileSource(const FileSource&) = delete;
  FileSource& operator=(const FileSource&) = delete;
  std::uint64_t size() const override { return size_; }
  void read(std::uint64_t offset, std::size_t n, unsigned char* dst) override;

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  std::uint64_t size_ = 0;
  std::uint64_t position_ = 0;
};

}  // namespace bodytwin::calib::detail
