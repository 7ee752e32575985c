#pragma once
// Reinterpreting raw bytes read back from the GPU as typed values.
#include <cstddef>
#include <cstring>
#include <vector>

namespace qtrace::engine {

template <class T>
std::vector<T> bytes_as(const std::vector<std::byte>& bytes) {
  std::vector<T> out(bytes.size() / sizeof(T));
  std::memcpy(out.data(), bytes.data(), out.size() * sizeof(T));
  return out;
}

}  // namespace qtrace::engine
