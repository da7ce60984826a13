#include "apps/pipeline/digest.hpp"

#include <cstdio>
#include <fstream>
#include <vector>

#include "core/error.hpp"

namespace bodytwin::pipeline {

Digest& Digest::add(const char* data, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    h_ ^= static_cast<unsigned char>(data[i]);
    h_ *= 1099511628211ull;
  }
  return *this;
}

Digest& Digest::field(const std::string& name, const std::string& value) {
  add(std::to_string(name.size()) + ":" + name + "=" + std::to_string(value.size()) + ":");
  return add(value);
}

std::string Digest::hex() const {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h_));
  return buf;
}

std::string file_digest(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open for reading (check that the file exists and is readable)");
  Digest d;
  std::vector<char> buf(1 << 16);
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    d.add(buf.data(), static_cast<std::size_t>(in.gcount()));
  }
  return d.hex();
}

}  // namespace bodytwin::pipeline
