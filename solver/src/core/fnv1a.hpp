// FNV-1a, 64 bit (Fowler, Noll, Vo): a fast hash that detects any single changed byte, used for
// the scene fingerprint and the checkpoint checksum. Not a defence against deliberate forgery.
#pragma once

#include <cstddef>
#include <cstdint>

namespace sluice {

inline constexpr std::uint64_t kFnv1aOffset = 0xcbf29ce484222325ULL;

// Continues hash over size bytes at data; chain calls to hash several buffers as one.
inline std::uint64_t fnv1a_64(const void* data, std::size_t size,
                              std::uint64_t hash = kFnv1aOffset) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) hash = (hash ^ bytes[i]) * 0x100000001b3ULL;
  return hash;
}

}  // namespace sluice
