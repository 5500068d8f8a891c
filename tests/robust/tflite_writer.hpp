#pragma once
// A small TFLite (FlatBuffer) writer for tests and fuzz seeds: enough of the schema to write graphs of a few
// operators with float32 or float16 constants, laid out front to back (every offset points forward, each vtable just
// before its table), which is valid FlatBuffer. Field numbers as in tensorflow/lite/schema/schema.fbs.
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace gf::test::tflite {

struct Obj;
using Ref = std::shared_ptr<Obj>;
// A table field: absent, a byte, an int32, or a reference to another object.
struct Val {
  enum Kind { kNone, kByte, kInt, kRef } kind = kNone;
  std::int32_t v = 0;
  Ref ref;
};
inline Val byte(int v) { return {Val::kByte, v, nullptr}; }
inline Val int32(int v) { return {Val::kInt, v, nullptr}; }
inline Val ref(Ref r) { return {Val::kRef, 0, std::move(r)}; }
inline Val none() { return {}; }

struct Obj {
  enum Kind { kTable, kTables, kInts, kBytes } kind = kTable;
  std::vector<Val> fields;            // kTable
  std::vector<Ref> items;             // kTables
  std::vector<std::int32_t> ints;     // kInts
  std::vector<unsigned char> bytes;   // kBytes (also strings)
};
inline Ref table(std::vector<Val> f) { auto o = std::make_shared<Obj>(); o->kind = Obj::kTable; o->fields = std::move(f); return o; }
inline Ref tables(std::vector<Ref> items) { auto o = std::make_shared<Obj>(); o->kind = Obj::kTables; o->items = std::move(items); return o; }
inline Ref ints(std::vector<std::int32_t> v) { auto o = std::make_shared<Obj>(); o->kind = Obj::kInts; o->ints = std::move(v); return o; }
inline Ref bytes(std::vector<unsigned char> v) { auto o = std::make_shared<Obj>(); o->kind = Obj::kBytes; o->bytes = std::move(v); return o; }
inline Ref str(const std::string& s) { return bytes({s.begin(), s.end()}); }

class Writer {
 public:
  std::vector<unsigned char> finish(const Ref& root) {
    b_.assign(8, 0);
    std::memcpy(&b_[4], "TFL3", 4);
    patch(0, write(root));
    return b_;
  }

 private:
  void put32(std::uint32_t v) { const auto at = b_.size(); b_.resize(at + 4); std::memcpy(&b_[at], &v, 4); }
  void put16(std::uint16_t v) { const auto at = b_.size(); b_.resize(at + 2); std::memcpy(&b_[at], &v, 2); }
  void patch(std::size_t at, std::size_t target) { const auto v = static_cast<std::uint32_t>(target - at); std::memcpy(&b_[at], &v, 4); }
  void align4() { while (b_.size() % 4) b_.push_back(0); }
  // Writes `o` (and what it refers to, after it); returns where it starts (a table: its soffset; a vector: its count).
  std::size_t write(const Ref& o) {
    align4();
    if (o->kind == Obj::kTable) {
      const std::size_t n = o->fields.size();
      const std::size_t vt = b_.size();
      put16(static_cast<std::uint16_t>(4 + 2 * n));
      put16(static_cast<std::uint16_t>(4 + 4 * n));
      for (std::size_t i = 0; i < n; ++i) put16(o->fields[i].kind == Val::kNone ? 0 : static_cast<std::uint16_t>(4 + 4 * i));
      align4();
      const std::size_t at = b_.size();
      put32(static_cast<std::uint32_t>(at - vt));  // soffset: the vtable is `at - vt` bytes before
      std::vector<std::pair<std::size_t, Ref>> later;
      for (auto& f : o->fields) {
        if (f.kind == Val::kRef) later.emplace_back(b_.size(), f.ref);
        put32(static_cast<std::uint32_t>(f.v));
      }
      for (auto& [slot, r] : later) patch(slot, write(r));
      return at;
    }
    const std::size_t at = b_.size();
    if (o->kind == Obj::kTables) {
      put32(static_cast<std::uint32_t>(o->items.size()));
      std::vector<std::size_t> slots;
      for (std::size_t i = 0; i < o->items.size(); ++i) {
        slots.push_back(b_.size());
        put32(0);
      }
      for (std::size_t i = 0; i < o->items.size(); ++i) patch(slots[i], write(o->items[i]));
    } else if (o->kind == Obj::kInts) {
      put32(static_cast<std::uint32_t>(o->ints.size()));
      for (auto v : o->ints) put32(static_cast<std::uint32_t>(v));
    } else {
      put32(static_cast<std::uint32_t>(o->bytes.size()));
      b_.insert(b_.end(), o->bytes.begin(), o->bytes.end());
      b_.push_back(0);
    }
    return at;
  }
  std::vector<unsigned char> b_;
};

inline std::vector<unsigned char> raw(const cv::Mat& m) {  // a continuous Mat's bytes
  const auto* p = m.ptr<unsigned char>();
  return {p, p + m.total() * m.elemSize()};
}

// A model: `input` (1 x H x W x C float32) -> CONV_2D with `weights` (O x KH x KW x C, float32 or, with fp16, float16
// behind a DEQUANTIZE), `bias` (O), `stride`, SAME (0) or VALID (1) padding, a fused activation (0 none, 1 RELU,
// 3 RELU6) -> output. `dequantized_shape` gives the DEQUANTIZE's output another shape (a corrupted file).
inline std::vector<unsigned char> conv_model(int h, int w, int c, const cv::Mat& weights /*O x KH x KW x C, CV_32F*/,
                                             const cv::Mat& bias, int stride, int padding, int activation, bool fp16,
                                             std::vector<int> dequantized_shape = {}) {
  const int o = weights.size[0], kh = weights.size[1], kw = weights.size[2];
  auto tensor = [](std::vector<int> shape, int type, int buffer, const std::string& name) {
    return table({ref(ints(std::move(shape))), byte(type), int32(buffer), ref(str(name))});
  };
  cv::Mat w16;
  weights.convertTo(w16, CV_16F);
  std::vector<Ref> ts{tensor({1, h, w, c}, 0, 0, "input"), tensor({o, kh, kw, c}, fp16 ? 1 : 0, 1, "weights"),
                      tensor({o}, 0, 2, "bias"), tensor({1, h, w, o}, 0, 0, "output")};
  std::vector<Ref> ops;
  int wt = 1;
  if (fp16) {
    ts.push_back(tensor(dequantized_shape.empty() ? std::vector<int>{o, kh, kw, c} : dequantized_shape, 0, 0, "weights_f32"));
    wt = 4;
    ops.push_back(table({int32(1), ref(ints({1})), ref(ints({4}))}));  // DEQUANTIZE
  }
  // Conv2DOptions: padding, stride_w, stride_h, fused_activation_function.
  const Ref options = table({byte(padding), int32(stride), int32(stride), byte(activation)});
  ops.push_back(table({int32(0), ref(ints({0, wt, 2})), ref(ints({3})), byte(1), ref(options)}));
  const Ref subgraph = table({ref(tables(ts)), ref(ints({0})), ref(ints({3})), ref(tables(ops))});
  // OperatorCode: deprecated_builtin_code, custom_code, version, builtin_code.
  const Ref codes = tables({table({byte(3), none(), int32(1), int32(3)}), table({byte(6), none(), int32(1), int32(6)})});
  const Ref buffers = tables({table({}), table({ref(bytes(raw(fp16 ? w16 : weights)))}), table({ref(bytes(raw(bias)))})});
  return Writer().finish(table({int32(3), ref(codes), ref(tables({subgraph})), none(), ref(buffers)}));
}

}  // namespace gf::test::tflite
