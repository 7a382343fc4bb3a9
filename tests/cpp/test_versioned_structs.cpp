// The struct_size rules of versioned structs (docs/api-stability.md), on a struct that stands
// for a future release: version 1 had {struct_size, a, b}; version 2 appended c. A version-1
// caller (smaller struct_size) must be read with c at its default and written without an
// overrun; a version-3 caller (larger) is accepted only with an all-zero unknown tail. 1.0 has
// one published size per public struct, so this is where the older-caller path is tested.
#include <gtest/gtest.h>

#include <cstddef>
#include <cstring>

#include "capi/marshal.h"

namespace {

struct Options {
  std::uint32_t struct_size;
  std::int32_t a;
  std::uint32_t b;
  double c;  // appended in "version 2"
};

// What version 1's header declared: its sizeof is the first published size.
struct OptionsVersion1 {
  std::uint32_t struct_size;
  std::int32_t a;
  std::uint32_t b;
};
constexpr std::size_t kVersion1Size = sizeof(OptionsVersion1);
static_assert(kVersion1Size <= offsetof(Options, c), "version 2 only appends");
constexpr Options kDefaults = {sizeof(Options), 1, 2, 3.5};

// A version-1 caller's struct followed by bytes the library must not touch.
struct Version1Caller {
  OptionsVersion1 options;
  unsigned char after[16];
};
static_assert(offsetof(Version1Caller, after) == kVersion1Size, "no padding between them");

using mofb::capi::ArgumentError;

TEST(VersionedStructs, OlderSmallerCallerIsReadWithDefaultsForNewerFields) {
  Version1Caller in{{static_cast<std::uint32_t>(kVersion1Size), -7, 9}, {}};
  std::memset(in.after, 0xAB, sizeof in.after);  // garbage beyond the caller's struct
  Options read = kDefaults;
  mofb::capi::read_versioned(read, reinterpret_cast<const Options*>(&in), kVersion1Size, "opts");
  EXPECT_EQ(read.a, -7);
  EXPECT_EQ(read.b, 9u);
  EXPECT_EQ(read.c, 3.5);  // the default, not the garbage after the caller's struct
  EXPECT_EQ(read.struct_size, sizeof(Options));
}

TEST(VersionedStructs, OlderSmallerOutputStructIsWrittenWithoutOverrun) {
  Version1Caller out{{static_cast<std::uint32_t>(kVersion1Size), 0, 0}, {}};
  std::memset(out.after, 0xCD, sizeof out.after);
  mofb::capi::write_versioned(reinterpret_cast<Options*>(&out), Options{0, 4, 5, 6.0},
                              kVersion1Size, "INIT");
  EXPECT_EQ(out.options.a, 4);
  EXPECT_EQ(out.options.b, 5u);
  EXPECT_EQ(out.options.struct_size, kVersion1Size);
  for (unsigned char byte : out.after) EXPECT_EQ(byte, 0xCD);
}

// A version-3 caller's output struct: the known part is written, its struct_size and the
// tail it initialised are left as they were (the rule every versioned output follows).
TEST(VersionedStructs, NewerLargerOutputStructKeepsItsSizeAndTail) {
  struct Version3Caller {
    Options options;
    unsigned char tail[16];
  } out{};
  std::memset(&out, 0xEF, sizeof out);
  out.options.struct_size = static_cast<std::uint32_t>(sizeof out);
  mofb::capi::write_versioned(&out.options, Options{0, 4, 5, 6.0}, kVersion1Size, "INIT");
  EXPECT_EQ(out.options.struct_size, sizeof out);
  EXPECT_EQ(out.options.a, 4);
  EXPECT_EQ(out.options.c, 6.0);
  for (unsigned char byte : out.tail) EXPECT_EQ(byte, 0xEF);
}

// A refused write leaves the caller's struct as it was.
TEST(VersionedStructs, OutputStructBelowTheFirstPublishedSizeIsRefusedUntouched) {
  Version1Caller out{{4, 11, 12}, {}};
  try {
    mofb::capi::write_versioned(reinterpret_cast<Options*>(&out), Options{0, 4, 5, 6.0},
                                kVersion1Size, "OPTIONS_INIT");
    FAIL() << "a struct_size below the first published size was accepted";
  } catch (const ArgumentError& e) {
    EXPECT_EQ(e.status, MOFB_EVERSION);
    EXPECT_NE(e.message.find("OPTIONS_INIT"), std::string::npos) << e.message;
  }
  EXPECT_EQ(out.options.struct_size, 4u);
  EXPECT_EQ(out.options.a, 11);
}

TEST(VersionedStructs, SizeBelowTheFirstPublishedOneIsRefused) {
  Options in = kDefaults;
  in.struct_size = kVersion1Size - 4;
  Options read = kDefaults;
  try {
    mofb::capi::read_versioned(read, &in, kVersion1Size, "opts");
    FAIL() << "accepted a size below the first published one";
  } catch (const ArgumentError& e) {
    EXPECT_EQ(e.status, MOFB_EVERSION);
    EXPECT_NE(e.message.find("opts: struct_size"), std::string::npos) << e.message;
  }
}

TEST(VersionedStructs, NewerLargerCallerNeedsAnAllZeroTail) {
  struct Version3Caller {
    Options known;
    std::uint64_t unknown;
  } in{kDefaults, 0};
  in.known.struct_size = sizeof in;
  in.known.a = 11;
  Options read = kDefaults;
  mofb::capi::read_versioned(read, &in.known, kVersion1Size, "opts");
  EXPECT_EQ(read.a, 11);
  in.unknown = 1;  // an option this library does not know is set
  try {
    mofb::capi::read_versioned(read, &in.known, kVersion1Size, "opts");
    FAIL() << "accepted a non-zero unknown tail";
  } catch (const ArgumentError& e) {
    EXPECT_EQ(e.status, MOFB_EVERSION);
    EXPECT_NE(e.message.find("unknown fields are set"), std::string::npos) << e.message;
  }
}

}  // namespace
