#pragma once
/// \file
/// Content digests for the pipeline cache: 64-bit FNV-1a (Fowler, Noll, Vo;
/// offset basis 14695981039346656037, prime 1099511628211) over bytes, shown
/// as 16 hex digits. A cache key, not a security measure: a collision would
/// need two different inputs of one step hashing alike (odds ~2^-64).

#include <cstddef>
#include <cstdint>
#include <string>

namespace bodytwin::pipeline {

class Digest {
 public:
  Digest& add(const char* data, std::size_t n);
  Digest& add(const std::string& bytes) { return add(bytes.data(), bytes.size()); }
  /// Adds a labelled field so ("ab","c") and ("a","bc") differ.
  Digest& field(const std::string& name, const std::string& value);
  std::uint64_t value() const { return h_; }
  std::string hex() const;

 private:
  std::uint64_t h_ = 14695981039346656037ull;
};

/// Digest of a whole file's bytes; throws InputError naming `path` if it cannot be read.
std::string file_digest(const std::string& path);

}  // namespace bodytwin::pipeline
