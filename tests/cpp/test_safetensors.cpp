#include "core/io/safetensors.h"

#include <gtest/gtest.h>

#include <stdlib.h>
#include <zlib.h>
#include "core_errors.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/util/error.h"

namespace mofb::core::io {
namespace {

using Json = nlohmann::json;
using OrderedJson = nlohmann::ordered_json;

const std::string kWhat = "test.safetensors";

// ---- fixtures ------------------------------------------------------------------------------

// Every dtype, a scalar, empty tensors (one in the middle, one at the end) and metadata with
// non-ASCII text.
TensorFile sample_file() {
  TensorFile file;
  add_tensor(file, "encoder.0.weight", {2, 3},
             std::vector<float>{1.5f, -2.0f, 0.25f, 3.0f, -0.5f, 1e-3f});
  add_tensor(file, "encoder.0.bias", {3}, std::vector<double>{0.1, -0.2, 1e300});
  add_tensor(file, "empty_matrix", {0, 3}, std::vector<float>{});
  add_tensor(file, "step", {}, std::vector<std::int64_t>{-1234567890123});
  add_tensor(file, "mask", {5}, std::vector<std::uint8_t>{0, 1, 255, 7, 128});
  add_tensor(file, "nothing", {0}, std::vector<std::uint8_t>{});
  file.metadata = {{"env", "ftn-6"},
                   {"config", "{\"hidden\": 256}"},
                   {"note",
                    "gr\xc3\xbc\xc3\x9f"
                    "e"}};
  return file;
}

// Small enough to corrupt at every byte.
TensorFile small_file() {
  TensorFile file;
  add_tensor(file, "weights", {2}, std::vector<float>{1.5f, -2.0f});
  add_tensor(file, "flags", {3}, std::vector<std::uint8_t>{1, 2, 3});
  file.metadata = {{"env", "ftn-6"}};
  return file;
}

// A fresh directory per test, removed afterwards.
class ScratchDirectory {
 public:
  ScratchDirectory() {
    std::string pattern = (std::filesystem::temp_directory_path() / "mofb-st-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~ScratchDirectory() { std::filesystem::remove_all(path_); }
  std::string path(const std::string& name) const { return path_ + "/" + name; }
  std::size_t entry_count() const {
    return static_cast<std::size_t>(std::distance(std::filesystem::directory_iterator(path_),
                                                  std::filesystem::directory_iterator()));
  }

 private:
  std::string path_;
};

// Runs `call`, expects Error(kind) and returns its message.

std::string decode_error(const std::string& bytes, ErrorKind kind = ErrorKind::io) {
  return error_message(kind, [&] { decode_safetensors(bytes, kWhat); });
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// ---- an independent reader, as a numpy user would write it ---------------------------------

std::uint64_t read_u64_le(const std::string& bytes, std::size_t at) {
  std::uint64_t value = 0;
  for (int i = 0; i < 8; ++i) {
    value |= static_cast<std::uint64_t>(static_cast<unsigned char>(bytes[at + i])) << (8 * i);
  }
  return value;
}

std::string u64_le(std::uint64_t value) {
  std::string bytes;
  for (int i = 0; i < 8; ++i) bytes.push_back(static_cast<char>((value >> (8 * i)) & 0xff));
  return bytes;
}

struct Layout {
  std::uint64_t header_length = 0;
  std::string header_text;
  Json header;
  std::string data;
};

Layout parse_layout(const std::string& bytes) {
  Layout layout;
  layout.header_length = read_u64_le(bytes, 0);
  layout.header_text = bytes.substr(8, layout.header_length);
  layout.header = Json::parse(layout.header_text);
  layout.data = bytes.substr(8 + layout.header_length);
  return layout;
}

std::uint32_t zlib_crc(const std::string& bytes) {
  return static_cast<std::uint32_t>(
      ::crc32(0L, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(bytes.size())));
}

std::string hex8(std::uint32_t value) {
  char text[9];
  std::snprintf(text, sizeof text, "%08x", value);
  return text;
}

// The tensor entries of a parsed header, sorted by data offsets.
std::vector<std::pair<std::string, Json>> entries_in_data_order(const Json& header) {
  std::vector<std::pair<std::string, Json>> entries;
  for (const auto& [name, entry] : header.items()) {
    if (name != "__metadata__") entries.emplace_back(name, entry);
  }
  std::stable_sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
    return a.second["data_offsets"] < b.second["data_offsets"];
  });
  return entries;
}

// mofb.header_crc32 computed from the definition in docs/checkpoint-format.md.
std::uint32_t documented_header_crc(const Json& header) {
  uLong crc = ::crc32(0L, Z_NULL, 0);
  auto add_u64 = [&crc](std::uint64_t value) {
    const std::string bytes = u64_le(value);
    crc = ::crc32(crc, reinterpret_cast<const Bytef*>(bytes.data()), 8);
  };
  auto add_string = [&](const std::string& text) {
    add_u64(text.size());
    crc = ::crc32(crc, reinterpret_cast<const Bytef*>(text.data()), static_cast<uInt>(text.size()));
  };
  const Json& metadata = header.at("__metadata__");  // a sorted map
  add_u64(metadata.size() - metadata.count("mofb.header_crc32"));
  for (const auto& [key, value] : metadata.items()) {
    if (key == "mofb.header_crc32") continue;
    add_string(key);
    add_string(value.get<std::string>());
  }
  const auto entries = entries_in_data_order(header);
  add_u64(entries.size());
  for (const auto& [name, entry] : entries) {
    add_string(name);
    add_string(entry["dtype"].get<std::string>());
    add_u64(entry["shape"].size());
    for (const Json& dim : entry["shape"]) add_u64(dim.get<std::uint64_t>());
    add_u64(entry["data_offsets"][0].get<std::uint64_t>());
    add_u64(entry["data_offsets"][1].get<std::uint64_t>());
  }
  return static_cast<std::uint32_t>(crc);
}

// A file with the given header text (unpadded) and data.
std::string raw_file(const std::string& header, const std::string& data = "") {
  return u64_le(header.size()) + header + data;
}

// ---- round trips ---------------------------------------------------------------------------

TEST(Safetensors, RoundTripKeepsTensorsTheirOrderAndMetadata) {
  const TensorFile file = sample_file();
  const TensorFile decoded = decode_safetensors(encode_safetensors(file), kWhat);
  EXPECT_TRUE(decoded == file);
  ASSERT_EQ(decoded.tensors.size(), 6u);
  EXPECT_EQ(decoded.tensors[2].name, "empty_matrix");
  EXPECT_EQ(decoded.tensors[3].shape, std::vector<std::int64_t>{});
  EXPECT_EQ(decoded.metadata.at("note"),
            "gr\xc3\xbc\xc3\x9f"
            "e");
  EXPECT_EQ(decoded.metadata.count(kFormatKey), 0u);  // the container's keys are consumed
}

TEST(Safetensors, EmptyTensorsKeepTheirOrderAtTheSameOffset) {
  TensorFile file;
  add_tensor(file, "z_first", {0}, std::vector<float>{});
  add_tensor(file, "a_second", {2, 0}, std::vector<double>{});
  add_tensor(file, "m_third", {1}, std::vector<float>{4.0f});
  add_tensor(file, "b_fourth", {0}, std::vector<std::uint8_t>{});
  EXPECT_TRUE(decode_safetensors(encode_safetensors(file), kWhat) == file);
}

TEST(Safetensors, FileWithNoTensorsAndNoMetadataRoundTrips) {
  const TensorFile empty;
  const std::string bytes = encode_safetensors(empty);
  EXPECT_TRUE(decode_safetensors(bytes, kWhat) == empty);
  EXPECT_EQ(parse_layout(bytes).data.size(), 0u);
}

TEST(Safetensors, SaveAndLoadRoundTripThroughAFile) {
  ScratchDirectory directory;
  const std::string path = directory.path("agent.safetensors");
  save_safetensors(path, sample_file());
  EXPECT_TRUE(load_safetensors(path) == sample_file());
  save_safetensors(path, small_file());  // replaces the first
  EXPECT_TRUE(load_safetensors(path) == small_file());
  EXPECT_EQ(directory.entry_count(), 1u);  // no temporary file left
}

TEST(Safetensors, TypedHelpersGiveTheValuesBack) {
  const TensorFile file = decode_safetensors(encode_safetensors(sample_file()), kWhat);
  EXPECT_EQ(require_values<float>(file, "encoder.0.weight", {2, 3}),
            (std::vector<float>{1.5f, -2.0f, 0.25f, 3.0f, -0.5f, 1e-3f}));
  EXPECT_EQ(require_values<double>(file, "encoder.0.bias", {3}),
            (std::vector<double>{0.1, -0.2, 1e300}));
  EXPECT_EQ(require_values<std::int64_t>(file, "step", {}),
            std::vector<std::int64_t>{-1234567890123});
  EXPECT_EQ(require_values<std::uint8_t>(file, "mask", {5}),
            (std::vector<std::uint8_t>{0, 1, 255, 7, 128}));
  EXPECT_TRUE(require_values<float>(file, "empty_matrix", {0, 3}).empty());
  double bias[3] = {};
  copy_tensor_values(require_tensor(file, "encoder.0.bias", kDtypeF64, {3}), bias, 3);
  EXPECT_EQ(bias[2], 1e300);
  EXPECT_EQ(find_tensor(file, "absent"), nullptr);
}

// ---- determinism and layout ----------------------------------------------------------------

TEST(Safetensors, EncodingIsDeterministic) {
  const std::string bytes = encode_safetensors(sample_file());
  EXPECT_EQ(encode_safetensors(sample_file()), bytes);
  TensorFile same = sample_file();
  same.metadata.clear();
  same.metadata.emplace("note",
                        "gr\xc3\xbc\xc3\x9f"
                        "e");  // another insertion order
  same.metadata.emplace("env", "ftn-6");
  same.metadata.emplace("config", "{\"hidden\": 256}");
  EXPECT_EQ(encode_safetensors(same), bytes);
  TensorFile reordered = sample_file();
  std::swap(reordered.tensors[0], reordered.tensors[1]);
  EXPECT_NE(encode_safetensors(reordered), bytes);  // the given order is kept
}

TEST(Safetensors, HeaderStartsAtByte8AndDataIsEightAligned) {
  // Names of every length mod 8, so every amount of padding occurs.
  for (std::size_t length = 1; length <= 16; ++length) {
    TensorFile file;
    add_tensor(file, std::string(length, 'n'), {1}, std::vector<double>{2.0});
    const std::string bytes = encode_safetensors(file);
    const Layout layout = parse_layout(bytes);
    EXPECT_EQ((8 + layout.header_length) % 8, 0u) << length;
    EXPECT_EQ(layout.header_text.front(), '{');
    const std::size_t json_end = layout.header_text.find_last_not_of(' ') + 1;
    EXPECT_EQ(layout.header_text[json_end - 1], '}');
    EXPECT_LT(layout.header_text.size() - json_end, 8u) << "more padding than needed";
    EXPECT_EQ(layout.data.size(), 8u);
  }
}

TEST(Safetensors, LayoutIsTheSafetensorsLayout) {
  const TensorFile file = sample_file();
  const std::string bytes = encode_safetensors(file);
  const Layout layout = parse_layout(bytes);
  ASSERT_TRUE(layout.header.is_object());

  // Tensors packed in the given order from offset 0, no gaps, ending at the end of the file.
  std::uint64_t expected_begin = 0;
  for (const Tensor& tensor : file.tensors) {
    const Json& entry = layout.header.at(tensor.name);
    EXPECT_EQ(entry.size(), 3u);
    EXPECT_EQ(entry.at("dtype"), tensor.dtype);
    EXPECT_EQ(entry.at("shape").get<std::vector<std::int64_t>>(), tensor.shape);
    const auto offsets = entry.at("data_offsets").get<std::vector<std::uint64_t>>();
    ASSERT_EQ(offsets.size(), 2u);
    EXPECT_EQ(offsets[0], expected_begin) << tensor.name;
    EXPECT_EQ(offsets[1] - offsets[0], tensor.bytes.size()) << tensor.name;
    EXPECT_EQ(layout.data.substr(offsets[0], offsets[1] - offsets[0]),
              std::string(tensor.bytes.begin(), tensor.bytes.end()));
    expected_begin = offsets[1];
  }
  EXPECT_EQ(expected_begin, layout.data.size());
  EXPECT_EQ(layout.header.size(), file.tensors.size() + 1);

  // The metadata first, then the tensors in the given order, in the raw text too.
  EXPECT_EQ(layout.header_text.rfind("{\"__metadata__\":{", 0), 0u);
  std::size_t previous = 0;
  for (const Tensor& tensor : file.tensors) {
    const std::size_t at = layout.header_text.find("\"" + tensor.name + "\":{\"dtype\"");
    ASSERT_NE(at, std::string::npos) << tensor.name;
    EXPECT_GT(at, previous) << tensor.name;
    previous = at;
  }

  // The container's metadata: marker, version and both checksums.
  const Json& metadata = layout.header.at("__metadata__");
  EXPECT_EQ(metadata.at("mofb.format"), "mofb-checkpoint");
  EXPECT_EQ(metadata.at("mofb.format_version"), "1");
  EXPECT_EQ(metadata.at("mofb.data_crc32"), hex8(zlib_crc(layout.data)));
  EXPECT_EQ(metadata.at("mofb.header_crc32"), hex8(documented_header_crc(layout.header)));
  EXPECT_EQ(metadata.at("env"), "ftn-6");
  EXPECT_EQ(metadata.size(), 7u);
}

TEST(Safetensors, DataIsLittleEndianAsNumpyReadsIt) {
  const Layout layout = parse_layout(encode_safetensors(sample_file()));
  // float32 1.5 is 0x3fc00000.
  const auto weight = layout.header.at("encoder.0.weight").at("data_offsets")[0].get<std::size_t>();
  EXPECT_EQ(layout.data.substr(weight, 4), std::string("\x00\x00\xc0\x3f", 4));
  // int64 -1234567890123 is 0xfffffee08e04fb35.
  const auto step = layout.header.at("step").at("data_offsets")[0].get<std::size_t>();
  EXPECT_EQ(layout.data.substr(step, 8), std::string("\x35\xfb\x04\x8e\xe0\xfe\xff\xff", 8));
  // np.frombuffer(data[begin:end], dtype="<f8").reshape(shape), by hand.
  const Json& bias = layout.header.at("encoder.0.bias");
  const auto begin = bias.at("data_offsets")[0].get<std::size_t>();
  double values[3];
  std::memcpy(values, layout.data.data() + begin, sizeof values);
  EXPECT_EQ(values[0], 0.1);
  EXPECT_EQ(values[1], -0.2);
  EXPECT_EQ(values[2], 1e300);
}

TEST(Safetensors, DecoderAcceptsOtherWritersKeyOrderWhitespaceAndPadding) {
  // As another tool might write it: tensors listed in reverse, the metadata last, indented
  // JSON, and padding that does not align the data.
  const std::string data = std::string("\x00\x00\xc0\x3f", 4) + "\x01\x02";
  Json content = {
      {"b", {{"dtype", "U8"}, {"shape", Json::array({2})}, {"data_offsets", Json::array({4, 6})}}},
      {"a", {{"dtype", "F32"}, {"shape", Json::array({1})}, {"data_offsets", Json::array({0, 4})}}},
      {"__metadata__",
       {{"mofb.format", "mofb-checkpoint"},
        {"mofb.format_version", "1"},
        {"mofb.data_crc32", hex8(zlib_crc(data))},
        {"k", "v"}}}};
  content["__metadata__"]["mofb.header_crc32"] = hex8(documented_header_crc(content));
  OrderedJson written = OrderedJson::object();
  written["b"] = content["b"];
  written["a"] = content["a"];
  written["__metadata__"] = content["__metadata__"];
  const TensorFile decoded = decode_safetensors(raw_file(written.dump(2) + "   ", data), kWhat);
  ASSERT_EQ(decoded.tensors.size(), 2u);
  EXPECT_EQ(decoded.tensors[0].name, "a");  // data order
  EXPECT_EQ(require_values<float>(decoded, "a", {1}), std::vector<float>{1.5f});
  EXPECT_EQ(require_values<std::uint8_t>(decoded, "b", {2}), (std::vector<std::uint8_t>{1, 2}));
  EXPECT_EQ(decoded.metadata, (std::map<std::string, std::string>{{"k", "v"}}));
}

// ---- the encoder's argument checks ---------------------------------------------------------

TEST(Safetensors, EncoderRejectsInvalidTensors) {
  auto with = [](Tensor tensor) {
    TensorFile file = small_file();
    file.tensors.push_back(std::move(tensor));
    return file;
  };
  const std::vector<std::pair<TensorFile, std::string>> cases = {
      {with({"", kDtypeU8, {1}, {0}}), "empty name"},
      {with({"weights", kDtypeU8, {1}, {0}}), "used twice"},
      {with({"__metadata__", kDtypeU8, {1}, {0}}), "reserved"},
      {with({"bad\xff", kDtypeU8, {1}, {0}}), "not valid UTF-8"},
      {with({"t", "F16", {1}, {0, 0}}), "unknown dtype \"F16\""},
      {with({"t", kDtypeU8, {-1}, {}}), "invalid shape [-1]"},
      {with({"t", kDtypeU8, {1LL << 40, 1LL << 40}, {}}), "invalid shape"},
      {with({"t", kDtypeF32, {2}, {0, 0, 0, 0}}), "need 8 bytes, but it holds 4"},
  };
  for (const auto& test_case : cases) {
    const std::string message =
        error_message(ErrorKind::invalid_argument, [&] { encode_safetensors(test_case.first); });
    EXPECT_TRUE(contains(message, test_case.second)) << message;
  }
}

TEST(Safetensors, EncoderRejectsReservedOrInvalidMetadata) {
  for (const char* key : {kFormatKey, kFormatVersionKey, kDataCrcKey, kHeaderCrcKey}) {
    TensorFile file = small_file();
    file.metadata[key] = "mine";
    const std::string message =
        error_message(ErrorKind::invalid_argument, [&] { encode_safetensors(file); });
    EXPECT_TRUE(contains(message, "reserved")) << message;
  }
  TensorFile file = small_file();
  file.metadata["ok"] = "\xc3";  // a truncated UTF-8 sequence
  EXPECT_TRUE(contains(
      error_message(ErrorKind::invalid_argument, [&] { encode_safetensors(file); }), "UTF-8"));
}

TEST(Safetensors, MakeTensorChecksTheValueCount) {
  const float values[3] = {1, 2, 3};
  const std::string message = error_message(ErrorKind::invalid_argument, [&] {
    make_tensor("w", {2, 2}, values, 3);
  });
  EXPECT_TRUE(contains(message, "\"w\": shape [2, 2] has 4 elements, but 3 values")) << message;
  error_message(ErrorKind::invalid_argument, [] { make_tensor<float>("w", {2}, nullptr, 2); });
  error_message(ErrorKind::invalid_argument, [&] { make_tensor("w", {-3}, values, 3); });
  EXPECT_EQ(make_tensor<float>("w", {0}, nullptr, 0).bytes.size(), 0u);
  EXPECT_EQ(make_tensor("w", {3}, values, 3).bytes.size(), 12u);
}

TEST(Safetensors, RequireTensorNamesTheTensorAndTheMismatch) {
  const TensorFile file = small_file();
  EXPECT_TRUE(
      contains(error_message(ErrorKind::io, [&] { require_tensor(file, "bias", kDtypeF32, {2}); }),
               "no tensor \"bias\""));
  EXPECT_TRUE(contains(
      error_message(ErrorKind::io, [&] { require_tensor(file, "weights", kDtypeF64, {2}); }),
      "tensor \"weights\" has dtype \"F32\", expected F64"));
  EXPECT_TRUE(contains(error_message(ErrorKind::io,
                                     [&] {
                                       require_tensor(file, "weights", kDtypeF32, {1, 2});
                                     }),
                       "tensor \"weights\" has shape [2], expected [1, 2]"));
  float out[3];
  EXPECT_TRUE(
      contains(error_message(ErrorKind::io, [&] { copy_tensor_values(file.tensors[0], out, 3); }),
               "expected 3 elements"));
}

// ---- corrupted input -----------------------------------------------------------------------

TEST(Safetensors, TruncationAtEveryLengthSaysTruncated) {
  for (const TensorFile& file : {small_file(), sample_file()}) {
    const std::string bytes = encode_safetensors(file);
    for (std::size_t length = 0; length < bytes.size(); ++length) {
      const std::string message = decode_error(bytes.substr(0, length));
      EXPECT_TRUE(contains(message, "truncated")) << length << ": " << message;
      EXPECT_EQ(message.rfind(kWhat + ": ", 0), 0u) << message;
    }
  }
}

TEST(Safetensors, FlippingAnyByteIsDetected) {
  const TensorFile file = small_file();
  const std::string bytes = encode_safetensors(file);
  const Layout layout = parse_layout(bytes);
  const std::size_t padding_begin = 8 + layout.header_text.find_last_not_of(' ') + 1;
  const std::size_t padding_end = 8 + layout.header_length;
  ASSERT_LT(padding_begin, padding_end) << "choose names that make this file need padding";
  std::size_t detected = 0;
  for (std::size_t at = 0; at < bytes.size(); ++at) {
    for (unsigned mask : {0x01u, 0x02u, 0x04u, 0x08u, 0x10u, 0x20u, 0x40u, 0x80u, 0xffu}) {
      std::string corrupted = bytes;
      corrupted[at] = static_cast<char>(static_cast<unsigned char>(corrupted[at]) ^ mask);
      try {
        const TensorFile decoded = decode_safetensors(corrupted, kWhat);
        // Only a change of padding may go unnoticed, and then nothing else changed.
        EXPECT_TRUE(at >= padding_begin && at < padding_end) << "undetected flip at " << at;
        EXPECT_TRUE(decoded == file);
      } catch (const Error& error) {
        EXPECT_TRUE(error.kind() == ErrorKind::io || error.kind() == ErrorKind::version)
            << error.what();
        ++detected;
      }
    }
  }
  EXPECT_GT(detected, 0u);
}

TEST(Safetensors, RandomMutationsGiveErrorsNotCrashes) {
  const std::string original = encode_safetensors(sample_file());
  std::mt19937 random(12345);
  for (int round = 0; round < 3000; ++round) {
    std::string bytes = original;
    const int edits = 1 + static_cast<int>(random() % 6);
    for (int edit = 0; edit < edits && !bytes.empty(); ++edit) {
      const std::size_t at = random() % bytes.size();
      switch (random() % 4) {
        case 0:
          bytes[at] = static_cast<char>(random());
          break;
        case 1:
          bytes.erase(at, 1 + random() % 16);
          break;
        case 2:
          bytes.insert(at, 1 + random() % 16, static_cast<char>(random()));
          break;
        default:
          bytes.resize(at);
          break;
      }
    }
    try {
      decode_safetensors(bytes, kWhat);
    } catch (const Error&) {
      // Expected for nearly every mutation; anything but Error escapes and fails the test.
    }
  }
}

TEST(Safetensors, MalformedHeadersGiveClearErrors) {
  const std::string meta =
      R"("__metadata__":{"mofb.format":"mofb-checkpoint","mofb.format_version":"1"})";
  auto with_tensor = [&](const std::string& entry) { return "{" + meta + ",\"t\":" + entry + "}"; };
  const std::string four(4, '\0');
  const std::vector<std::pair<std::string, std::string>> cases = {
      {raw_file(""), "not a JSON object"},
      {raw_file("[]"), "not a JSON object"},
      {raw_file("{\"a\":1}\t"), "not a JSON object"},  // padding other than spaces
      {raw_file("{"), "not a JSON object"},
      {raw_file("{\"a\":}"), "not valid JSON"},
      {raw_file("{\"a\":\"\xff\"}"), "not valid JSON"},
      {raw_file("{\"a\":\"\x01\"}"), "not valid JSON"},
      {raw_file("{\"a\":1,\"a\":2}"), "the key \"a\" twice"},
      {raw_file("{\"b\":{\"a\":1,\"a\":2}}"), "the key \"a\" twice"},
      {raw_file("{}"), "no \"__metadata__\""},
      {raw_file(R"({"t":{"dtype":"F32","shape":[1],"data_offsets":[0,4]}})", four),
       "not a libmofb checkpoint"},
      {raw_file("{\"__metadata__\":[]}"), "\"__metadata__\" is not a JSON object"},
      {raw_file("{\"__metadata__\":{\"k\":1}}"), "metadata key \"k\" is not a string"},
      {raw_file("{\"__metadata__\":{}}"), "not a libmofb checkpoint"},
      {raw_file(R"({"__metadata__":{"mofb.format":"other"}})"), "not a libmofb checkpoint"},
      {raw_file(R"({"__metadata__":{"mofb.format":"mofb-checkpoint"}})"),
       "no \"mofb.format_version\""},
      {raw_file(with_tensor("[]")), "tensor \"t\": its entry is not a JSON object"},
      {raw_file(with_tensor(R"({"dtype":"F16","shape":[1],"data_offsets":[0,2]})")),
       "unsupported dtype \"F16\""},
      {raw_file(with_tensor(R"({"dtype":5,"shape":[1],"data_offsets":[0,2]})")),
       "\"dtype\" is not a string"},
      {raw_file(with_tensor(R"({"shape":[1],"data_offsets":[0,4]})")), "no \"dtype\""},
      {raw_file(with_tensor(R"({"dtype":"F32","data_offsets":[0,4]})")), "no \"shape\""},
      {raw_file(with_tensor(R"({"dtype":"F32","shape":[1]})")), "no \"data_offsets\""},
      {raw_file(with_tensor(R"({"dtype":"F32","shape":[1],"data_offsets":[0,4],"x":0})")),
       "unknown field \"x\""},
      {raw_file(with_tensor(R"({"dtype":"F32","shape":[-1],"data_offsets":[0,4]})")),
       "negative dimension -1"},
      {raw_file(with_tensor(R"({"dtype":"F32","shape":[1.5],"data_offsets":[0,4]})")),
       "non-integer number"},
      {raw_file(with_tensor(R"({"dtype":"F32","shape":["1"],"data_offsets":[0,4]})")),
       "holds a string"},
      {raw_file(with_tensor(R"({"dtype":"F32","shape":3,"data_offsets":[0,4]})")),
       "\"shape\" is not an array"},
      {raw_file(
           with_tensor(R"({"dtype":"U8","shape":[9223372036854775808],"data_offsets":[0,4]})")),
       "too large for int64"},
      {raw_file(
           with_tensor(R"({"dtype":"F64","shape":[4294967296,4294967296],"data_offsets":[0,4]})")),
       "too many elements"},
      {raw_file(with_tensor(R"({"dtype":"F32","shape":[1],"data_offsets":[0,8]})"), four + four),
       "need 4 bytes, but its data_offsets span 8"},
      {raw_file(with_tensor(R"({"dtype":"F32","shape":[1],"data_offsets":[8,4]})")),
       "end before they begin"},
      {raw_file(with_tensor(R"({"dtype":"F32","shape":[1],"data_offsets":[4]})")),
       "not a pair of non-negative integers"},
      {raw_file(with_tensor(R"({"dtype":"F32","shape":[1],"data_offsets":[-4,0]})")),
       "not a pair of non-negative integers"},
      {raw_file(with_tensor(R"({"dtype":"F32","shape":[1],"data_offsets":[4,8]})"), four + four),
       "starts at data offset 4, leaving a gap after offset 0"},
      {raw_file("{" + meta +
                    R"(,"a":{"dtype":"F32","shape":[1],"data_offsets":[0,4]},)"
                    R"("b":{"dtype":"F32","shape":[1],"data_offsets":[8,12]}})",
                four + four + four),
       "tensor \"b\" starts at data offset 8, leaving a gap after offset 4"},
      {raw_file("{" + meta +
                    R"(,"a":{"dtype":"F32","shape":[2],"data_offsets":[0,8]},)"
                    R"("b":{"dtype":"F32","shape":[1],"data_offsets":[4,8]}})",
                four + four),
       "tensor \"b\" overlaps tensor \"a\""},
      {raw_file(with_tensor(R"({"dtype":"F32","shape":[2],"data_offsets":[0,8]})"), four),
       "truncated: the tensors need 8 data bytes but only 4 are present"},
      {raw_file(with_tensor(R"({"dtype":"F32","shape":[1],"data_offsets":[0,4]})"), four + "xy"),
       "2 unexpected trailing bytes after the last tensor"},
      {raw_file(with_tensor(R"({"dtype":"F32","shape":[1],"data_offsets":[0,4]})"), four),
       "no \"mofb.data_crc32\""},
      {raw_file("{" + meta.substr(0, meta.size() - 1) +
                    R"(,"mofb.data_crc32":"2144DF1C"},"t":{"dtype":"F32","shape":[1],)"
                    R"("data_offsets":[0,4]}})",
                four),
       "not 8 lowercase hex digits"},
  };
  for (const auto& [bytes, expected] : cases) {
    const std::string message = decode_error(bytes);
    EXPECT_TRUE(contains(message, expected)) << "expected \"" << expected << "\" in: " << message;
    EXPECT_EQ(message.rfind(kWhat + ": ", 0), 0u) << message;
  }
}

TEST(Safetensors, ImplausibleOrTooLongHeaderLength) {
  EXPECT_TRUE(contains(decode_error(u64_le(kMaxHeaderBytes + 1) + "{}"), "implausible"));
  EXPECT_TRUE(contains(decode_error(u64_le(~std::uint64_t{0}) + "{}"), "implausible"));
  EXPECT_TRUE(contains(decode_error(u64_le(100) + "{}"),
                       "truncated: the header needs 100 bytes but only 2 follow"));
}

TEST(Safetensors, DeeplyNestedJsonIsAnErrorNotACrash) {
  const std::size_t depth = 200000;
  const std::string meta =
      R"({"__metadata__":{"mofb.format":"mofb-checkpoint","mofb.format_version":"1"},"t":)";
  const std::string arrays = meta + std::string(depth, '[') + std::string(depth, ']') + "}";
  EXPECT_TRUE(contains(decode_error(raw_file(arrays)), "not a JSON object"));
  std::string objects = meta;
  for (std::size_t i = 0; i < depth; ++i) objects += "{\"a\":";
  objects += "0" + std::string(depth + 1, '}');
  EXPECT_TRUE(contains(decode_error(raw_file(objects)), "unknown field \"a\""));
}

// Replaces the first `from` in `bytes` by `to` (same length, so offsets stay valid).
std::string replaced(std::string bytes, const std::string& from, const std::string& to) {
  EXPECT_EQ(from.size(), to.size());
  const std::size_t at = bytes.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return bytes.replace(at, from.size(), to);
}

TEST(Safetensors, OtherFormatVersionIsAVersionError) {
  const std::string bytes = encode_safetensors(small_file());
  const std::string version_7 =
      replaced(bytes, "\"mofb.format_version\":\"1\"", "\"mofb.format_version\":\"7\"");
  EXPECT_EQ(decode_error(version_7, ErrorKind::version),
            kWhat + ": unsupported checkpoint version 7 (this library reads version 1)");
  const std::string version_x =
      replaced(bytes, "\"mofb.format_version\":\"1\"", "\"mofb.format_version\":\"x\"");
  EXPECT_EQ(decode_error(version_x, ErrorKind::version),
            kWhat + ": unsupported checkpoint version \"x\" (this library reads version 1)");
}

TEST(Safetensors, ChecksumMismatchMeansCorruption) {
  const std::string bytes = encode_safetensors(small_file());
  std::string data_changed = bytes;
  data_changed.back() = static_cast<char>(data_changed.back() + 1);
  EXPECT_TRUE(contains(decode_error(data_changed), "checksum mismatch: the file is corrupted"));
  // Header content the data checksum does not cover: a metadata value, a tensor name.
  EXPECT_TRUE(contains(decode_error(replaced(bytes, "ftn-6", "ftn-7")),
                       "checksum mismatch: the file is corrupted"));
  EXPECT_TRUE(contains(decode_error(replaced(bytes, "\"weights\"", "\"weighTs\"")),
                       "checksum mismatch: the file is corrupted"));
}

TEST(Safetensors, TrailingBytesAreRejected) {
  EXPECT_TRUE(contains(decode_error(encode_safetensors(small_file()) + std::string(8, '\0')),
                       "8 unexpected trailing bytes"));
}

TEST(Safetensors, LoadAndSaveNameThePath) {
  ScratchDirectory directory;
  const std::string missing = directory.path("missing.safetensors");
  std::string message = error_message(ErrorKind::io, [&] { load_safetensors(missing); });
  EXPECT_EQ(message.rfind(missing + ": ", 0), 0u) << message;
  const std::string nowhere = directory.path("no/such/dir/agent.safetensors");
  message = error_message(ErrorKind::io, [&] { save_safetensors(nowhere, small_file()); });
  EXPECT_EQ(message.rfind(nowhere + ": ", 0), 0u) << message;
  EXPECT_TRUE(contains(message, "No such file or directory")) << message;

  const std::string path = directory.path("agent.safetensors");
  save_safetensors(path, small_file());
  message = error_message(ErrorKind::io, [&] { load_safetensors(path, 10); });
  EXPECT_TRUE(contains(message, "limit of 10 bytes")) << message;
  const std::string bytes = encode_safetensors(small_file());
  {
    std::FILE* out = std::fopen(path.c_str(), "wb");
    ASSERT_NE(out, nullptr);
    std::fwrite(bytes.data(), 1, bytes.size() - 3, out);
    std::fclose(out);
  }
  message = error_message(ErrorKind::io, [&] { load_safetensors(path); });
  EXPECT_EQ(message.rfind(path + ": the file is truncated", 0), 0u) << message;
}

}  // namespace
}  // namespace mofb::core::io
