#ifndef AIRPATH_MSGS__EXAMPLE_HPP_
#define AIRPATH_MSGS__EXAMPLE_HPP_

// Deterministic example samples for tests: every field set to a non-default value.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <new>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "airpath_msgs/msgs.hpp"
#include "airpath_msgs/traits.hpp"

namespace airpath::msg {

/// Owns the strings and sequence buffers of samples built by fill_example; frees them all in its
/// destructor. Such samples must not be passed to dds_sample_free or the generated *_free macros.
class Arena {
 public:
  Arena() = default;
  Arena(const Arena&) = delete;
  Arena& operator=(const Arena&) = delete;
  ~Arena() {
    for (const Block& b : blocks_) ::operator delete(b.memory, std::align_val_t{b.alignment});
  }

  /// 'count' value-initialized objects of the C type 'T', valid until the arena is destroyed.
  template <class T>
  T* make_array(size_t count) {
    static_assert(std::is_trivially_destructible_v<T>, "the arena never runs destructors");
    auto* items = static_cast<T*>(allocate(count * sizeof(T), alignof(T)));
    std::uninitialized_value_construct_n(items, count);
    return items;
  }

  /// A NUL-terminated copy of 'text', valid until the arena is destroyed.
  char* make_string(std::string_view text) {
    char* s = make_array<char>(text.size() + 1);
    std::memcpy(s, text.data(), text.size());
    return s;
  }

 private:
  struct Block {
    void* memory;
    size_t alignment;
  };

  void* allocate(size_t bytes, size_t alignment) {
    blocks_.reserve(blocks_.size() + 1);  // so push_back cannot throw after the allocation
    void* memory = ::operator new(bytes == 0 ? 1 : bytes, std::align_val_t{alignment});
    blocks_.push_back(Block{memory, alignment});
    return memory;
  }

  std::vector<Block> blocks_;
};

namespace internal {

/// Length of every sequence that fill_example builds.
inline constexpr uint32_t kExampleSequenceLength = 3;

// Gives each leaf field the next value of a counter that starts at the seed.
class ExampleFiller {
 public:
  ExampleFiller(Arena& arena, uint32_t seed) : arena_(arena), counter_(seed) {}

  template <class T>
  void fill(T& v, std::string_view name) {
    if constexpr (std::is_same_v<T, bool>) {
      v = true;
    } else if constexpr (std::is_same_v<T, char>) {
      v = static_cast<char>('a' + next() % 26);
    } else if constexpr (std::is_same_v<T, char*>) {
      v = arena_.make_string(std::string(name) + "_" + std::to_string(next()));
    } else if constexpr (IdlBoundedString<T>) {
      // "<name>_<n>" cut to the bound, but never empty.
      const std::string text =
          std::string(name.empty() ? "s" : name) + "_" + std::to_string(next());
      const size_t n = text.size() < std::extent_v<T> ? text.size() : std::extent_v<T> - 1;
      std::memcpy(v, text.data(), n);
      v[n] = '\0';
    } else if constexpr (std::is_enum_v<T>) {
      static_assert(IdlEnum<T>, "enum without EnumTraits");
      // Any enumerator but the first, which is the default.
      const auto& values = EnumTraits<T>::kValues;
      v = values.size() > 1 ? values[1 + next() % (values.size() - 1)] : values[0];
    } else if constexpr (std::is_floating_point_v<T>) {
      v = static_cast<T>(next() % 1000) + static_cast<T>(0.25);  // never 0, exact in float
    } else if constexpr (std::is_integral_v<T>) {
      v = static_cast<T>(1 + next() % 100);  // 1..100 fits every integer type
    } else if constexpr (std::is_array_v<T>) {
      for (auto& item : v) fill(item, name);
    } else if constexpr (IdlSequence<T>) {
      using Item = std::remove_pointer_t<decltype(v._buffer)>;
      v._buffer = arena_.make_array<Item>(kExampleSequenceLength);
      v._maximum = kExampleSequenceLength;
      v._length = kExampleSequenceLength;
      v._release = false;  // the arena owns the buffer
      for (uint32_t i = 0; i < kExampleSequenceLength; ++i) fill(v._buffer[i], name);
    } else {
      static_assert(IdlStruct<T>, "not an airpath_msgs field type");
      StructTraits<T>::for_each_field(v, [&](const char* field, auto& f) { fill(f, field); });
    }
  }

 private:
  uint32_t next() noexcept { return counter_++; }

  Arena& arena_;
  uint32_t counter_;
};

}  // namespace internal

/// Sets every field of 'm' to a deterministic non-default value that depends on 'seed':
/// numbers non-zero, bools true, enums not their first enumerator, strings non-empty
/// ("<field>_<n>", cut to the bound of a bounded string), sequences of length 3 with their items
/// filled the same way.
/// Strings and buffers come from 'arena'; whatever 'm' pointed to before is not freed.
template <IdlStruct T>
void fill_example(T& m, Arena& arena, uint32_t seed) {
  internal::ExampleFiller(arena, seed).fill(m, "");
}

}  // namespace airpath::msg

#endif  // AIRPATH_MSGS__EXAMPLE_HPP_
