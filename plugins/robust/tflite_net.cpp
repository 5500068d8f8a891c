#include "tflite_net.hpp"

#include <cstring>
#include <fstream>
#include <map>
#include <stdexcept>

namespace gf::robust {

namespace {

// TFLite's schema (tensorflow/lite/schema/schema.fbs): the field numbers and enum values read here.
enum Op {
  kAdd = 0, kAveragePool = 1, kConv = 3, kDepthwiseConv = 4, kDequantize = 6, kFullyConnected = 9, kLogistic = 14,
  kMaxPool = 17, kRelu = 19, kRelu6 = 21, kMean = 40,
};
enum TensorType { kFloat32 = 0, kFloat16 = 1, kInt32 = 2 };
enum Activation { kNone = 0, kActRelu = 1, kActRelu6 = 3 };

struct Bad : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A FlatBuffer read with every offset checked against the buffer's size.
class Flat {
 public:
  explicit Flat(const std::vector<unsigned char>& b) : b_(b) {}
  struct Table {
    std::size_t at = 0;
    std::vector<std::uint16_t> fields;
  };
  std::uint32_t u32(std::size_t o) const { return read<std::uint32_t>(o); }
  std::int32_t i32(std::size_t o) const { return read<std::int32_t>(o); }
  std::uint8_t u8(std::size_t o) const { return read<std::uint8_t>(o); }
  std::size_t deref(std::size_t p) const {
    const std::uint64_t to = static_cast<std::uint64_t>(p) + u32(p);
    if (to + 4 > b_.size()) throw Bad("an offset at byte " + std::to_string(p) + " points past the end (truncated?)");
    return static_cast<std::size_t>(to);
  }
  Table table(std::size_t at) const {
    Table t{at, {}};
    const std::int64_t vt = static_cast<std::int64_t>(at) - i32(at);
    if (vt < 0 || static_cast<std::uint64_t>(vt) + 4 > b_.size()) throw Bad("a table at byte " + std::to_string(at) + " has no vtable");
    const std::uint16_t len = read<std::uint16_t>(static_cast<std::size_t>(vt));
    if (len < 4 || len % 2 || static_cast<std::uint64_t>(vt) + len > b_.size())
      throw Bad("a table at byte " + std::to_string(at) + " has a bad vtable");
    for (std::size_t k = 4; k < len; k += 2) t.fields.push_back(read<std::uint16_t>(static_cast<std::size_t>(vt) + k));
    return t;
  }
  // The field's position, or 0 when absent.
  std::size_t field(const Table& t, std::size_t i) const {
    if (i >= t.fields.size() || t.fields[i] == 0) return 0;
    const std::size_t p = t.at + t.fields[i];
    if (p >= b_.size()) throw Bad("a field at byte " + std::to_string(p) + " lies past the end");
    return p;
  }
  Table sub(const Table& t, std::size_t i, const char* what) const {
    const std::size_t p = field(t, i);
    if (!p) throw Bad(std::string("no ") + what);
    return table(deref(p));
  }
  // A vector of 4-byte elements: positions of its elements.
  std::vector<std::size_t> vec(const Table& t, std::size_t i) const {
    std::vector<std::size_t> out;
    const std::size_t p = field(t, i);
    if (!p) return out;
    const std::size_t v = deref(p);
    const std::uint32_t n = u32(v);
    if (static_cast<std::uint64_t>(n) * 4 > b_.size() - v - 4) throw Bad("a vector at byte " + std::to_string(v) + " runs past the end");
    for (std::uint32_t k = 0; k < n; ++k) out.push_back(v + 4 + 4 * std::size_t{k});
    return out;
  }
  std::vector<int> ints(const Table& t, std::size_t i) const {
    std::vector<int> out;
    for (auto p : vec(t, i)) out.push_back(i32(p));
    return out;
  }
  // A byte vector's start and length.
  std::pair<std::size_t, std::size_t> bytes(const Table& t, std::size_t i) const {
    const std::size_t p = field(t, i);
    if (!p) return {0, 0};
    const std::size_t v = deref(p);
    const std::uint32_t n = u32(v);
    if (n > b_.size() - v - 4) throw Bad("a byte vector at byte " + std::to_string(v) + " runs past the end");
    return {v + 4, n};
  }
  std::string str(const Table& t, std::size_t i) const {
    auto [at, n] = bytes(t, i);
    return n ? std::string(reinterpret_cast<const char*>(&b_[at]), n) : std::string();
  }
  int byte_field(const Table& t, std::size_t i, int def) const {
    const std::size_t p = field(t, i);
    return p ? u8(p) : def;
  }
  int int_field(const Table& t, std::size_t i, int def) const {
    const std::size_t p = field(t, i);
    return p ? i32(p) : def;
  }
  const unsigned char* data(std::size_t at) const { return &b_[at]; }

 private:
  template <class T>
  T read(std::size_t o) const {
    if (o > b_.size() || b_.size() - o < sizeof(T)) throw Bad("a read at byte " + std::to_string(o) + " lies past the end (truncated?)");
    T v;
    std::memcpy(&v, &b_[o], sizeof(T));
    return v;
  }
  const std::vector<unsigned char>& b_;
};

struct Tensor {
  std::vector<int> shape;
  int type = 0;
  std::uint32_t buffer = 0;
  std::string name;
};

int count(const std::vector<int>& shape) {
  long long n = 1;
  for (int s : shape) {
    if (s <= 0 || s > (1 << 24)) throw Bad("a tensor has the dimension " + std::to_string(s));
    n *= s;
    if (n > (1 << 28)) throw Bad("a tensor is too large");
  }
  return static_cast<int>(n);
}

std::string padding_mode(int v) { return v == 0 ? "SAME" : "VALID"; }

}  // namespace

std::string tflite_op_name(int code) {
  static const std::map<int, std::string> names{
      {0, "ADD"}, {1, "AVERAGE_POOL_2D"}, {2, "CONCATENATION"}, {3, "CONV_2D"}, {4, "DEPTHWISE_CONV_2D"},
      {6, "DEQUANTIZE"}, {9, "FULLY_CONNECTED"}, {14, "LOGISTIC"}, {17, "MAX_POOL_2D"}, {18, "MUL"}, {19, "RELU"},
      {21, "RELU6"}, {22, "RESHAPE"}, {23, "RESIZE_BILINEAR"}, {25, "SOFTMAX"}, {28, "TANH"}, {34, "PAD"},
      {39, "TRANSPOSE"}, {40, "MEAN"}, {41, "SUB"}, {42, "DIV"}, {43, "SQUEEZE"}, {45, "STRIDED_SLICE"},
      {54, "PRELU"}, {117, "HARD_SWISH"}};
  auto it = names.find(code);
  return it != names.end() ? it->second : "op " + std::to_string(code);
}

bool load_tflite(const std::string& path, TfliteNet& out, std::string& error) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    error = path + ": cannot open the file";
    return false;
  }
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  return load_tflite_bytes(bytes, path, out, error);
}

bool load_tflite_bytes(const std::vector<unsigned char>& b, const std::string& name, TfliteNet& out, std::string& error) {
  try {
    if (b.size() < 8 || std::memcmp(&b[4], "TFL3", 4) != 0) throw Bad("not a TFLite model (no \"TFL3\" identifier at byte 4)");
    Flat fb(b);
    const Flat::Table model = fb.table(fb.deref(0));
    // Model: 1 operator_codes, 2 subgraphs, 4 buffers. OperatorCode: 0 deprecated_builtin_code (byte), 3 builtin_code.
    std::vector<int> codes;
    for (auto p : fb.vec(model, 1)) {
      const Flat::Table c = fb.table(fb.deref(p));
      int code = fb.int_field(c, 3, 0);
      if (code == 0) code = fb.byte_field(c, 0, 0);
      codes.push_back(code);
    }
    const auto subgraphs = fb.vec(model, 2);
    if (subgraphs.size() != 1) throw Bad(std::to_string(subgraphs.size()) + " subgraphs (one is read)");
    const auto buffers = fb.vec(model, 4);
    // SubGraph: 0 tensors, 1 inputs, 2 outputs, 3 operators. Tensor: 0 shape, 1 type, 2 buffer, 3 name.
    const Flat::Table sg = fb.table(fb.deref(subgraphs[0]));
    std::vector<Tensor> ts;
    for (auto p : fb.vec(sg, 0)) {
      const Flat::Table t = fb.table(fb.deref(p));
      ts.push_back({fb.ints(t, 0), fb.byte_field(t, 1, 0), static_cast<std::uint32_t>(fb.int_field(t, 2, 0)), fb.str(t, 3)});
    }
    auto tensor = [&](int i) -> const Tensor& {
      if (i < 0 || static_cast<std::size_t>(i) >= ts.size()) throw Bad("tensor index " + std::to_string(i) + " out of range");
      return ts[static_cast<std::size_t>(i)];
    };
    // Constant data, as float32 in the file's layout.
    std::map<int, cv::Mat> consts;
    auto constant = [&](int i, const std::string& what) -> cv::Mat {
      const Tensor& t = tensor(i);
      if (auto it = consts.find(i); it != consts.end()) {
        // A DEQUANTIZE's output: its own shape must hold what its input held.
        if (it->second.total() != static_cast<std::size_t>(count(t.shape)))
          throw Bad(what + " (tensor '" + t.name + "') has " + std::to_string(count(t.shape)) + " values in its shape but " +
                    std::to_string(it->second.total()) + " from its DEQUANTIZE");
        return it->second;
      }
      if (t.buffer == 0 || t.buffer >= buffers.size()) throw Bad(what + " (tensor '" + t.name + "') is not a constant");
      const Flat::Table buf = fb.table(fb.deref(buffers[t.buffer]));
      auto [at, n] = fb.bytes(buf, 0);
      const int cnt = count(t.shape);
      const std::size_t elem = t.type == kFloat16 ? 2 : 4;
      if (t.type != kFloat32 && t.type != kFloat16 && t.type != kInt32)
        throw Bad(what + " (tensor '" + t.name + "') has type " + std::to_string(t.type) + " (float32, float16 and int32 are read)");
      if (n != elem * static_cast<std::size_t>(cnt))
        throw Bad(what + " (tensor '" + t.name + "') holds " + std::to_string(n) + " bytes for " + std::to_string(cnt) + " values");
      cv::Mat m;
      const int cvtype = t.type == kFloat16 ? CV_16F : t.type == kInt32 ? CV_32S : CV_32F;
      cv::Mat(1, cnt, cvtype, const_cast<unsigned char*>(fb.data(at))).convertTo(m, CV_32F);
      consts[i] = m;
      return m;
    };
    const std::vector<int> ins = fb.ints(sg, 1), outs = fb.ints(sg, 2);
    if (ins.size() != 1) throw Bad(std::to_string(ins.size()) + " graph inputs (one is read)");
    const Tensor& input = tensor(ins[0]);
    if (input.shape.size() != 4 || input.shape[0] != 1 || input.type != kFloat32)
      throw Bad("the input '" + input.name + "' is not a float32 1 x H x W x C image");
    (void)count(input.shape);  // each dimension 1..2^24, the whole bounded
    TfliteNet net;
    net.input = {input.name, input.shape};
    net.net.setInputsNames({"input"});
    std::map<int, int> producer{{ins[0], 0}};  // tensor -> dnn layer id (output 0)
    std::map<int, std::string> layer_names;   // dnn layer id -> name
    auto from = [&](int i, const std::string& what) {
      auto it = producer.find(i);
      if (it == producer.end()) throw Bad(what + " (tensor '" + tensor(i).name + "') is not computed before it is read");
      return it->second;
    };
    const auto ops = fb.vec(sg, 3);
    net.operators = static_cast<int>(ops.size());
    for (std::size_t k = 0; k < ops.size(); ++k) {
      // Operator: 0 opcode_index, 1 inputs, 2 outputs, 4 builtin_options.
      const Flat::Table op = fb.table(fb.deref(ops[k]));
      const int ci = fb.int_field(op, 0, 0);
      if (ci < 0 || static_cast<std::size_t>(ci) >= codes.size()) throw Bad("operator " + std::to_string(k) + " has no operator code");
      const int code = codes[static_cast<std::size_t>(ci)];
      const std::string where = "operator " + std::to_string(k) + " (" + tflite_op_name(code) + ")";
      const std::vector<int> oi = fb.ints(op, 1), oo = fb.ints(op, 2);
      if (oi.empty() || oo.size() != 1) throw Bad(where + ": " + std::to_string(oi.size()) + " inputs and " + std::to_string(oo.size()) + " outputs");
      Flat::Table opt;
      const bool has_opt = fb.field(op, 4) != 0;
      if (has_opt) opt = fb.table(fb.deref(fb.field(op, 4)));
      auto ob = [&](std::size_t i, int def) { return has_opt ? fb.byte_field(opt, i, def) : def; };
      // A stride, dilation or pool size: 1..64 (0 would divide by zero in the network).
      auto oint = [&](std::size_t i, int def) {
        const int v = has_opt ? fb.int_field(opt, i, def) : def;
        if (v < 1 || v > 64) throw Bad(where + ": option " + std::to_string(i) + " is " + std::to_string(v) + " (1..64 is built)");
        return v;
      };
      const std::string lname = "op" + std::to_string(k) + "_" + tensor(oo[0]).name;
      cv::dnn::LayerParams lp;
      lp.name = lname;
      int act = kNone;
      int id = -1;
      auto add = [&](const std::string& type, std::initializer_list<int> inputs) {
        lp.type = type;
        id = net.net.addLayer(lname, type, lp);
        layer_names[id] = lname;
        int port = 0;
        for (int t : inputs) net.net.connect(from(t, where + "'s input"), 0, id, port++);
      };
      switch (code) {
        case kDequantize:
          consts[oo[0]] = constant(oi[0], where + "'s input");
          continue;
        case kConv:
        case kDepthwiseConv: {
          if (oi.size() < 2) throw Bad(where + ": no weights");
          const cv::Mat w = constant(oi[1], where + "'s weights");  // holds exactly count(s) values, each dimension >= 1
          const std::vector<int>& s = tensor(oi[1]).shape;  // CONV_2D: O x H x W x I; DEPTHWISE: 1 x H x W x O
          if (s.size() != 4 || (code == kDepthwiseConv && s[0] != 1)) throw Bad(where + ": weights of an unexpected shape");
          const int O = code == kConv ? s[0] : s[3], H = s[1], W = s[2], I = code == kConv ? s[3] : 1;
          if (H > 64 || W > 64) throw Bad(where + ": a " + std::to_string(H) + " x " + std::to_string(W) + " kernel (up to 64 is built)");
          const int sz[] = {O, I, H, W};
          cv::Mat wt(4, sz, CV_32F);
          const float* src = w.ptr<float>();
          float* dst = wt.ptr<float>();
          for (int o = 0; o < O; ++o)
            for (int i = 0; i < I; ++i)
              for (int h = 0; h < H; ++h)
                for (int x = 0; x < W; ++x)
                  dst[((o * I + i) * H + h) * W + x] = code == kConv ? src[((o * H + h) * W + x) * I + i] : src[(h * W + x) * O + o];
          lp.set("kernel_h", H);
          lp.set("kernel_w", W);
          lp.set("num_output", O);
          lp.set("pad_mode", padding_mode(ob(0, 0)));
          lp.set("stride_w", oint(1, 1));
          lp.set("stride_h", oint(2, 1));
          // Conv2DOptions: 3 activation, 4/5 dilation; DepthwiseConv2DOptions: 3 depth_multiplier, 4 activation, 5/6 dilation.
          const int f = code == kConv ? 3 : 4;
          act = ob(static_cast<std::size_t>(f), kNone);
          lp.set("dilation_w", oint(static_cast<std::size_t>(f + 1), 1));
          lp.set("dilation_h", oint(static_cast<std::size_t>(f + 2), 1));
          if (code == kDepthwiseConv) {
            // One group per input channel: output channels c * multiplier ... read input channel c.
            const std::vector<int>& is = tensor(oi[0]).shape;
            const int C = is.size() == 4 ? is[3] : O;
            if (C < 1 || O % C != 0) throw Bad(where + ": " + std::to_string(O) + " outputs from " + std::to_string(C) + " channels");
            lp.set("group", C);
          }
          lp.blobs.push_back(wt);
          const bool bias = oi.size() > 2 && oi[2] >= 0;
          lp.set("bias_term", bias);
          if (bias) {
            const cv::Mat bv = constant(oi[2], where + "'s bias");
            if (bv.total() != static_cast<std::size_t>(O)) throw Bad(where + ": " + std::to_string(bv.total()) + " biases for " + std::to_string(O) + " outputs");
            lp.blobs.push_back(bv.reshape(1, 1));
          }
          add("Convolution", {oi[0]});
          break;
        }
        case kAdd:
          if (oi.size() != 2) throw Bad(where + ": " + std::to_string(oi.size()) + " inputs");
          lp.set("operation", "sum");
          act = ob(0, kNone);
          add("Eltwise", {oi[0], oi[1]});
          break;
        case kMaxPool:
        case kAveragePool:
          // Pool2DOptions: 0 padding, 1/2 stride, 3/4 filter, 5 activation.
          lp.set("pool", code == kMaxPool ? "max" : "ave");
          lp.set("pad_mode", padding_mode(ob(0, 0)));
          lp.set("stride_w", oint(1, 1));
          lp.set("stride_h", oint(2, 1));
          lp.set("kernel_w", oint(3, 1));
          lp.set("kernel_h", oint(4, 1));
          act = ob(5, kNone);
          add("Pooling", {oi[0]});
          break;
        case kMean: {
          const cv::Mat axes = oi.size() == 2 ? constant(oi[1], where + "'s axes") : cv::Mat();
          if (axes.total() != 2 || axes.at<float>(0) != 1 || axes.at<float>(1) != 2)
            throw Bad(where + ": only a mean over height and width (axes 1, 2) is built");
          lp.set("pool", "ave");
          lp.set("global_pooling", true);
          add("Pooling", {oi[0]});
          break;
        }
        case kFullyConnected: {
          if (oi.size() < 2) throw Bad(where + ": no weights");
          const std::vector<int>& in = tensor(oi[0]).shape;
          if (in.size() == 4 && in[1] * in[2] != 1) throw Bad(where + ": an input with height or width above 1 is not built");
          const cv::Mat w = constant(oi[1], where + "'s weights");
          const std::vector<int>& s = tensor(oi[1]).shape;
          if (s.size() != 2) throw Bad(where + ": weights of an unexpected shape");
          lp.set("num_output", s[0]);
          lp.set("axis", 1);
          lp.blobs.push_back(w.reshape(1, s[0]));
          const bool bias = oi.size() > 2 && oi[2] >= 0;
          lp.set("bias_term", bias);
          if (bias) {
            const cv::Mat bv = constant(oi[2], where + "'s bias");
            if (bv.total() != static_cast<std::size_t>(s[0])) throw Bad(where + ": " + std::to_string(bv.total()) + " biases for " + std::to_string(s[0]) + " outputs");
            lp.blobs.push_back(bv.reshape(1, 1));
          }
          act = ob(0, kNone);
          add("InnerProduct", {oi[0]});
          break;
        }
        case kLogistic: add("Sigmoid", {oi[0]}); break;
        case kRelu: add("ReLU", {oi[0]}); break;
        case kRelu6:
          lp.set("min_value", 0.f);
          lp.set("max_value", 6.f);
          add("ReLU6", {oi[0]});
          break;
        default: throw Bad(where + " is not one of the operators this reader builds (docs/robust.md)");
      }
      if (act != kNone) {
        if (act != kActRelu && act != kActRelu6) throw Bad(where + ": fused activation " + std::to_string(act) + " is not built");
        cv::dnn::LayerParams ap;
        ap.name = lname + "_act";
        if (act == kActRelu6) {
          ap.set("min_value", 0.f);
          ap.set("max_value", 6.f);
        }
        ap.type = act == kActRelu ? "ReLU" : "ReLU6";
        const int a = net.net.addLayer(ap.name, ap.type, ap);
        net.net.connect(id, 0, a, 0);
        id = a;
        layer_names[id] = ap.name;
      }
      producer[oo[0]] = id;
    }
    for (int o : outs) {
      const int id = from(o, "the graph's output");
      if (id == 0) throw Bad("the graph's output '" + tensor(o).name + "' is its input");
      net.outputs.push_back({tensor(o).name, tensor(o).shape});
      net.output_layers.push_back(layer_names[id]);
    }
    if (outs.empty()) throw Bad("the graph has no outputs");
    out = std::move(net);
    return true;
  } catch (const Bad& e) {
    error = name + ": " + e.what();
  } catch (const cv::Exception& e) {
    error = name + ": OpenCV could not build the network: " + e.msg;
  }
  return false;
}

}  // namespace gf::robust
