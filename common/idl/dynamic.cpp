#include "common/idl/dynamic.hpp"

#include "common/core/file.hpp"

#include <bit>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

namespace ece::idl {

// ============================== parser ====================================================

namespace {

struct Token {
  enum Kind { kIdent, kNumber, kSymbol, kEnd } kind;
  std::string text;
  int line;
};

std::vector<Token> tokenize(const std::string& src, const std::string& file, std::vector<std::string>& includes) {
  std::vector<Token> out;
  int line = 1;
  std::size_t i = 0;
  const std::size_t n = src.size();
  bool line_start = true;
  while (i < n) {
    char c = src[i];
    if (c == '\n') {
      ++line;
      ++i;
      line_start = true;
      continue;
    }
    if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
      continue;
    }
    if (c == '#' && line_start) {  // preprocessor: only #include matters (guards are implied)
      std::size_t e = src.find('\n', i);
      std::string directive = src.substr(i, e == std::string::npos ? std::string::npos : e - i);
      if (directive.rfind("#include", 0) == 0) {
        auto q1 = directive.find('"');
        auto q2 = directive.rfind('"');
        if (q1 == std::string::npos || q2 <= q1) {
          throw Error(file + ":" + std::to_string(line) + ": only #include \"file.idl\" is supported");
        }
        includes.push_back(directive.substr(q1 + 1, q2 - q1 - 1));
      }
      i = e == std::string::npos ? n : e;
      continue;
    }
    line_start = false;
    if (c == '/' && i + 1 < n && src[i + 1] == '/') {
      while (i < n && src[i] != '\n') ++i;
      continue;
    }
    if (c == '/' && i + 1 < n && src[i + 1] == '*') {
      std::size_t e = src.find("*/", i + 2);
      if (e == std::string::npos) throw Error(file + ":" + std::to_string(line) + ": unterminated comment");
      for (std::size_t k = i; k < e; ++k) line += src[k] == '\n';
      i = e + 2;
      continue;
    }
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      std::size_t s = i;
      while (i < n && (std::isalnum(static_cast<unsigned char>(src[i])) || src[i] == '_')) ++i;
      out.push_back({Token::kIdent, src.substr(s, i - s), line});
      continue;
    }
    if (std::isdigit(static_cast<unsigned char>(c))) {
      std::size_t s = i;
      while (i < n && std::isalnum(static_cast<unsigned char>(src[i]))) ++i;
      out.push_back({Token::kNumber, src.substr(s, i - s), line});
      continue;
    }
    if (c == ':' && i + 1 < n && src[i + 1] == ':') {
      out.push_back({Token::kSymbol, "::", line});
      i += 2;
      continue;
    }
    if (c == '"') {  // string literal inside an annotation argument
      std::size_t e = src.find('"', i + 1);
      out.push_back({Token::kSymbol, "\"", line});
      i = e == std::string::npos ? n : e + 1;
      continue;
    }
    out.push_back({Token::kSymbol, std::string(1, c), line});
    ++i;
  }
  out.push_back({Token::kEnd, "", line});
  return out;
}

const std::map<std::string, Kind>& primitiveKeywords() {
  static const std::map<std::string, Kind> k = {
      {"boolean", Kind::kBool},   {"octet", Kind::kOctet}, {"char", Kind::kChar},     {"int8", Kind::kInt8},
      {"uint8", Kind::kUInt8},    {"int16", Kind::kInt16}, {"uint16", Kind::kUInt16}, {"int32", Kind::kInt32},
      {"uint32", Kind::kUInt32},  {"int64", Kind::kInt64}, {"uint64", Kind::kUInt64}, {"float", Kind::kFloat32},
      {"double", Kind::kFloat64}, {"short", Kind::kInt16}, {"string", Kind::kString}};
  return k;
}

}  // namespace

class Parser {
 public:
  Parser(TypeRegistry& reg, std::vector<Token> toks, std::string file)
      : reg_(reg), toks_(std::move(toks)), file_(std::move(file)) {}

  void parseDefinitions() {
    while (peek().kind != Token::kEnd) definition();
  }

 private:
  const Token& peek(std::size_t k = 0) const { return toks_[std::min(pos_ + k, toks_.size() - 1)]; }
  Token next() { return toks_[std::min(pos_++, toks_.size() - 1)]; }
  [[noreturn]] void fail(const std::string& what) const {
    throw Error(file_ + ":" + std::to_string(peek().line) + ": " + what + " (at '" + peek().text + "')");
  }
  bool accept(const std::string& s) {
    if (peek().text == s && peek().kind != Token::kEnd) {
      ++pos_;
      return true;
    }
    return false;
  }
  void expect(const std::string& s) {
    if (!accept(s)) fail("expected '" + s + "'");
  }
  std::string ident() {
    if (peek().kind != Token::kIdent) fail("expected an identifier");
    return next().text;
  }
  std::uint32_t number() {
    if (peek().kind != Token::kNumber) fail("expected a number");
    return static_cast<std::uint32_t>(std::stoul(next().text, nullptr, 0));
  }
  std::string scope() const {
    std::string s;
    for (const auto& m : scope_) s += m + "::";
    return s;
  }
  void annotations() {
    while (accept("@")) {
      ident();
      if (accept("(")) {
        int depth = 1;
        while (depth > 0 && peek().kind != Token::kEnd) {
          if (peek().text == "(") ++depth;
          if (peek().text == ")") --depth;
          next();
        }
      }
    }
  }

  void definition() {
    annotations();
    if (accept(";")) return;
    const std::string kw = ident();
    if (kw == "module") {
      scope_.push_back(ident());
      expect("{");
      while (!accept("}")) definition();
      expect(";");
      scope_.pop_back();
    } else if (kw == "struct") {
      structDef();
    } else if (kw == "enum") {
      enumDef();
    } else if (kw == "typedef") {
      const Type* t = typeSpec();
      std::string name = ident();
      t = arraySuffix(t);
      expect(";");
      reg_.named_[scope() + name] = t;
      reg_.type_file_[scope() + name] = file_;
    } else {
      fail("unsupported IDL construct '" + kw + "'");
    }
  }

  void structDef() {
    const std::string name = ident();
    if (accept(";")) return;  // forward declaration
    if (accept(":")) fail("struct inheritance is not supported");
    Type t;
    t.kind = Kind::kStruct;
    t.name = scope() + name;
    expect("{");
    while (!accept("}")) {
      annotations();
      const Type* mt = typeSpec();
      do {
        Member m;
        m.name = ident();
        m.type = arraySuffix(mt);
        annotations();
        t.members.push_back(m);
      } while (accept(","));
      expect(";");
    }
    expect(";");
    if (t.members.empty()) fail("empty struct '" + t.name + "'");
    Type* added = reg_.add(std::move(t));
    reg_.named_[added->name] = added;
    reg_.type_file_[added->name] = file_;
  }

  void enumDef() {
    Type t;
    t.kind = Kind::kEnum;
    t.name = scope() + ident();
    expect("{");
    do {
      annotations();
      t.enumerators.push_back(ident());
    } while (accept(","));
    expect("}");
    expect(";");
    Type* added = reg_.add(std::move(t));
    reg_.named_[added->name] = added;
    reg_.type_file_[added->name] = file_;
  }

  const Type* arraySuffix(const Type* t) {
    std::vector<std::uint32_t> dims;
    while (accept("[")) {
      dims.push_back(number());
      expect("]");
    }
    // int a[2][3] is an array of 2 arrays of 3.
    for (auto it = dims.rbegin(); it != dims.rend(); ++it) {
      Type a;
      a.kind = Kind::kArray;
      a.name = "array";
      a.element = t;
      a.bound = *it;
      t = reg_.add(std::move(a));
    }
    return t;
  }

  const Type* primitive(Kind k, const std::string& name) {
    Type t;
    t.kind = k;
    t.name = name;
    return reg_.add(std::move(t));
  }

  const Type* typeSpec() {
    const std::string w = ident();
    if (w == "sequence") {
      expect("<");
      Type s;
      s.kind = Kind::kSequence;
      s.name = "sequence";
      s.element = typeSpec();
      if (accept(",")) s.bound = number();
      expect(">");
      return reg_.add(std::move(s));
    }
    if (w == "string") {
      Type s;
      s.kind = Kind::kString;
      s.name = "string";
      if (accept("<")) {
        s.bound = number();
        expect(">");
      }
      return reg_.add(std::move(s));
    }
    if (w == "unsigned") {
      const std::string w2 = ident();
      if (w2 == "short") return primitive(Kind::kUInt16, "uint16");
      if (w2 == "long") {
        if (accept("long")) return primitive(Kind::kUInt64, "uint64");
        return primitive(Kind::kUInt32, "uint32");
      }
      fail("unsupported type 'unsigned " + w2 + "'");
    }
    if (w == "long") {
      if (accept("long")) return primitive(Kind::kInt64, "int64");
      if (peek().text == "double") fail("long double is not supported");
      return primitive(Kind::kInt32, "int32");
    }
    if (auto it = primitiveKeywords().find(w); it != primitiveKeywords().end()) return primitive(it->second, w);
    // scoped name
    std::string name = w;
    bool absolute = false;
    if (w.empty()) absolute = true;
    while (accept("::")) name += "::" + ident();
    return resolve(name, absolute);
  }

  const Type* resolve(const std::string& name, bool absolute) const {
    if (!absolute) {
      for (std::size_t depth = scope_.size() + 1; depth-- > 0;) {
        std::string prefix;
        for (std::size_t i = 0; i < depth; ++i) prefix += scope_[i] + "::";
        if (auto it = reg_.named_.find(prefix + name); it != reg_.named_.end()) return it->second;
      }
    }
    if (auto it = reg_.named_.find(name); it != reg_.named_.end()) return it->second;
    fail("unknown type '" + name + "'");
  }

  TypeRegistry& reg_;
  std::vector<Token> toks_;
  std::string file_;
  std::size_t pos_ = 0;
  std::vector<std::string> scope_;
};

TypeRegistry::TypeRegistry() = default;

Type* TypeRegistry::add(Type t) {
  storage_.push_back(std::move(t));
  return &storage_.back();
}

TypeRegistry TypeRegistry::fromDirectory(const std::string& dir) {
  TypeRegistry reg;
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    if (e.path().extension() == ".idl") files.push_back(e.path().string());
  }
  if (ec) throw Error("cannot read IDL directory '" + dir + "': " + ec.message());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) reg.parseFile(f, dir);
  return reg;
}

void TypeRegistry::parseFile(const std::string& path, const std::string& include_dir) {
  const std::string canon = std::filesystem::weakly_canonical(path).string();
  if (parsed_files_.count(canon)) return;
  parsed_files_.insert(canon);
  const auto text = readFile(path);
  if (!text) throw Error("cannot open IDL file '" + path + "': " + text.error());
  parseText(*text, canon, include_dir);
}

void TypeRegistry::parseText(const std::string& text, const std::string& filename, const std::string& include_dir) {
  std::vector<std::string> includes;
  auto toks = tokenize(text, filename, includes);
  for (const auto& inc : includes) {
    parseFile((std::filesystem::path(include_dir.empty() ? std::filesystem::path(filename).parent_path().string()
                                                         : include_dir) /
               inc)
                  .string(),
              include_dir);
  }
  Parser(*this, std::move(toks), filename).parseDefinitions();
}

const Type* TypeRegistry::find(const std::string& scoped_name) const {
  auto it = named_.find(scoped_name);
  return it == named_.end() ? nullptr : it->second;
}

std::vector<std::string> TypeRegistry::structNames() const {
  std::vector<std::string> out;
  for (const auto& [name, t] : named_) {
    if (t->kind == Kind::kStruct && t->name == name) out.push_back(name);
  }
  return out;
}

std::string TypeRegistry::sourceOf(const std::string& scoped_name) const {
  auto it = type_file_.find(scoped_name);
  if (it == type_file_.end()) return "";
  const auto text = readFile(it->second);
  return text ? *text : "";
}

// ============================== CDR =======================================================

namespace {

std::size_t primitiveSize(Kind k) {
  switch (k) {
    case Kind::kBool:
    case Kind::kOctet:
    case Kind::kChar:
    case Kind::kInt8:
    case Kind::kUInt8: return 1;
    case Kind::kInt16:
    case Kind::kUInt16: return 2;
    case Kind::kInt32:
    case Kind::kUInt32:
    case Kind::kFloat32:
    case Kind::kEnum: return 4;
    case Kind::kInt64:
    case Kind::kUInt64:
    case Kind::kFloat64: return 8;
    default: return 0;
  }
}

class Reader {
 public:
  Reader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {
    if (size < 4) throw Error("sample of " + std::to_string(size) + " bytes has no encapsulation header");
    if (data[0] != 0 || data[1] > 1) throw Error("unsupported encapsulation (expected plain CDR / XCDR1)");
    swap_ = (data[1] == 1) != (std::endian::native == std::endian::little);
    pos_ = 4;
  }
  void align(std::size_t n, const std::string& path) {
    std::size_t off = (pos_ - 4) % n;
    if (off) need((n - off), path), pos_ += n - off;
  }
  void need(std::size_t n, const std::string& path) const {
    if (n > size_ - pos_) {
      throw Error((path.empty() ? std::string("sample") : path) + ": needs " + std::to_string(n) + " bytes, " +
                  std::to_string(size_ - pos_) + " left");
    }
  }
  template <class T>
  T read(const std::string& path) {
    align(sizeof(T), path);
    need(sizeof(T), path);
    T v;
    std::memcpy(&v, data_ + pos_, sizeof(T));
    if (swap_ && sizeof(T) > 1) {
      auto* b = reinterpret_cast<unsigned char*>(&v);
      std::reverse(b, b + sizeof(T));
    }
    pos_ += sizeof(T);
    return v;
  }
  void skip(std::size_t n, const std::string& path) {
    need(n, path);
    pos_ += n;
  }
  const std::uint8_t* here() const { return data_ + pos_; }
  std::size_t left() const { return size_ - pos_; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_;
  bool swap_ = false;
};

std::string join(const std::string& path, const std::string& member) {
  return path.empty() ? member : path + "." + member;
}
std::string index(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

nlohmann::json readPrimitive(Reader& r, const Type& t, const std::string& path) {
  switch (t.kind) {
    case Kind::kBool: {
      auto v = r.read<std::uint8_t>(path);
      if (v > 1) throw Error(path + ": boolean byte " + std::to_string(v) + " is neither 0 nor 1");
      return v == 1;
    }
    case Kind::kOctet:
    case Kind::kUInt8: return r.read<std::uint8_t>(path);
    case Kind::kChar: return std::string(1, static_cast<char>(r.read<std::uint8_t>(path)));
    case Kind::kInt8: return r.read<std::int8_t>(path);
    case Kind::kInt16: return r.read<std::int16_t>(path);
    case Kind::kUInt16: return r.read<std::uint16_t>(path);
    case Kind::kInt32: return r.read<std::int32_t>(path);
    case Kind::kUInt32: return r.read<std::uint32_t>(path);
    case Kind::kInt64: return r.read<std::int64_t>(path);
    case Kind::kUInt64: return r.read<std::uint64_t>(path);
    case Kind::kFloat32: return r.read<float>(path);
    case Kind::kFloat64: return r.read<double>(path);
    default: return nullptr;
  }
}

// build == false: validate only.
nlohmann::json readValue(Reader& r, const Type& t, const std::string& path, bool build, std::size_t max_array) {
  switch (t.kind) {
    case Kind::kString: {
      const auto len = r.read<std::uint32_t>(path);
      if (len == 0) throw Error(path + ": string length 0 (CDR strings include their NUL)");
      r.need(len, path);
      if (t.bound && len - 1 > t.bound)
        throw Error(path + ": string of " + std::to_string(len - 1) + " exceeds bound " + std::to_string(t.bound));
      std::string s(reinterpret_cast<const char*>(r.here()), len - 1);
      r.skip(len, path);
      return build ? nlohmann::json(s) : nlohmann::json();
    }
    case Kind::kEnum: {
      const auto v = r.read<std::uint32_t>(path);
      if (v >= t.enumerators.size()) throw Error(path + ": enum value " + std::to_string(v) + " is not a " + t.name);
      return build ? nlohmann::json(t.enumerators[v]) : nlohmann::json();
    }
    case Kind::kStruct: {
      nlohmann::json o = build ? nlohmann::json::object() : nlohmann::json();
      for (const auto& m : t.members) {
        auto v = readValue(r, *m.type, join(path, m.name), build, max_array);
        if (build) o[m.name] = std::move(v);
      }
      return o;
    }
    case Kind::kSequence:
    case Kind::kArray: {
      std::uint32_t n = t.bound;
      if (t.kind == Kind::kSequence) {
        n = r.read<std::uint32_t>(path);
        if (t.bound && n > t.bound)
          throw Error(path + ": sequence of " + std::to_string(n) + " exceeds bound " + std::to_string(t.bound));
      }
      const std::size_t psize = primitiveSize(t.element->kind);
      if (psize > 0 && t.element->kind != Kind::kEnum) {
        // Primitive run: one bounds check instead of n reads when not building JSON.
        if (n > 0) r.align(psize, path);
        if (static_cast<std::uint64_t>(n) * psize > r.left()) {
          throw Error(path + ": " + std::to_string(n) + " elements of " + std::to_string(psize) + " bytes exceed the " +
                      std::to_string(r.left()) + " bytes left");
        }
        if (!build) {
          r.skip(n * psize, path);
          return nullptr;
        }
        if (max_array && n > max_array) {
          r.skip(n * psize, path);
          return "<" + std::to_string(n) + " elements>";
        }
      } else if (n > r.left()) {
        // Every element takes at least one byte: a cheap sanity bound against huge lengths.
        throw Error(path + ": sequence length " + std::to_string(n) + " exceeds the " + std::to_string(r.left()) +
                    " bytes left");
      }
      nlohmann::json a = build ? nlohmann::json::array() : nlohmann::json();
      for (std::uint32_t i = 0; i < n; ++i) {
        auto v = t.element->kind == Kind::kString || t.element->kind == Kind::kStruct ||
                         t.element->kind == Kind::kEnum || t.element->kind == Kind::kSequence ||
                         t.element->kind == Kind::kArray
                     ? readValue(r, *t.element, index(path, i), build, max_array)
                     : readPrimitive(r, *t.element, index(path, i));
        if (build) a.push_back(std::move(v));
      }
      return a;
    }
    default: return readPrimitive(r, t, path);
  }
}

class Writer {
 public:
  Writer() { buf_ = {0x00, 0x01, 0x00, 0x00}; }  // CDR_LE
  void align(std::size_t n) {
    std::size_t off = (buf_.size() - 4) % n;
    if (off) buf_.resize(buf_.size() + (n - off), 0);
  }
  template <class T>
  void write(T v) {
    align(sizeof(T));
    static_assert(std::endian::native == std::endian::little, "encoder writes little endian");
    const auto* b = reinterpret_cast<const std::uint8_t*>(&v);
    buf_.insert(buf_.end(), b, b + sizeof(T));
  }
  void bytes(const void* p, std::size_t n) {
    const auto* b = static_cast<const std::uint8_t*>(p);
    buf_.insert(buf_.end(), b, b + n);
  }
  // Keeps geometric growth: many small reserves must not reallocate each time.
  void reserve(std::size_t more) {
    if (buf_.size() + more > buf_.capacity()) buf_.reserve(std::max(buf_.size() + more, 2 * buf_.capacity()));
  }
  std::vector<std::uint8_t> take() { return std::move(buf_); }

 private:
  std::vector<std::uint8_t> buf_;
};

// A member's path as a chain of stack frames: spelled out only for an error message, so a
// 10 MB octet sequence does not build ten million strings.
struct Path {
  const Path* parent = nullptr;
  const std::string* member = nullptr;  // else an element index
  std::size_t element = 0;

  Path child(const std::string& name) const { return {this, &name, 0}; }
  Path at(std::size_t i) const { return {this, nullptr, i}; }
  std::string str() const {
    if (!parent) return "";
    const std::string base = parent->str();
    return member ? join(base, *member) : index(base, element);
  }
  // Never empty: the top-level value is "value".
  std::string name() const {
    std::string s = str();
    return s.empty() ? "value" : s;
  }
};

[[noreturn]] void wrongJson(const Path& path, const char* expected, const nlohmann::json& v) {
  throw Error(path.name() + ": expected " + expected + ", got " + std::string(v.type_name()));
}

template <class T>
T integer(const nlohmann::json& v, const Path& path) {
  if (v.is_null()) return T{};
  if (!v.is_number_integer()) wrongJson(path, "an integer", v);
  if (v.is_number_unsigned()) {
    auto u = v.get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(std::numeric_limits<T>::max()))
      throw Error(path.name() + ": " + std::to_string(u) + " is out of range");
    return static_cast<T>(u);
  }
  auto s = v.get<std::int64_t>();
  if (s < static_cast<std::int64_t>(std::numeric_limits<T>::min()) ||
      (s > 0 && static_cast<std::uint64_t>(s) > static_cast<std::uint64_t>(std::numeric_limits<T>::max()))) {
    throw Error(path.name() + ": " + std::to_string(s) + " is out of range");
  }
  return static_cast<T>(s);
}

double real(const nlohmann::json& v, const Path& path) {
  // decode() turns NaN into a number that dumps as null (JSON has no NaN), so an explicit
  // null reads back as NaN; a missing member never gets here (it is zero).
  if (v.is_null()) return std::numeric_limits<double>::quiet_NaN();
  if (!v.is_number()) wrongJson(path, "a number", v);
  return v.get<double>();
}

bool isReal(Kind k) { return k == Kind::kFloat32 || k == Kind::kFloat64; }

const char* expectedJson(Kind k) {
  switch (k) {
    case Kind::kBool: return "a boolean";
    case Kind::kString: return "a string";
    case Kind::kEnum: return "an enumerator name";
    case Kind::kStruct: return "an object";
    case Kind::kSequence:
    case Kind::kArray: return "an array";
    case Kind::kFloat32:
    case Kind::kFloat64: return "a number";
    default: return "an integer";
  }
}

// v == nullptr: the member is absent. It encodes as its zero value, or fails in strict mode.
void writeValue(Writer& w, const Type& t, const nlohmann::json* v, const Path& path, EncodeMode mode) {
  static const nlohmann::json kNull;
  if (!v) {
    if (mode == EncodeMode::kStrict) throw Error(path.name() + ": missing (strict encoding needs every field)");
    // Zero, not NaN: a float member left out means 0 like every other member.
    if (isReal(t.kind)) {
      static const nlohmann::json kZero = 0.0;
      v = &kZero;
    } else {
      v = &kNull;
    }
  } else if (mode == EncodeMode::kStrict && v->is_null() && !isReal(t.kind)) {
    wrongJson(path, expectedJson(t.kind), *v);
  }
  const nlohmann::json& j = *v;
  switch (t.kind) {
    case Kind::kBool:
      if (!j.is_null() && !j.is_boolean()) wrongJson(path, "a boolean", j);
      w.write<std::uint8_t>(j.is_boolean() && j.get<bool>() ? 1 : 0);
      return;
    case Kind::kChar:
      if (j.is_string() && j.get_ref<const std::string&>().size() == 1) {
        w.write<std::uint8_t>(static_cast<std::uint8_t>(j.get_ref<const std::string&>()[0]));
        return;
      }
      w.write<std::uint8_t>(integer<std::uint8_t>(j, path));
      return;
    case Kind::kOctet:
    case Kind::kUInt8: w.write(integer<std::uint8_t>(j, path)); return;
    case Kind::kInt8: w.write(integer<std::int8_t>(j, path)); return;
    case Kind::kInt16: w.write(integer<std::int16_t>(j, path)); return;
    case Kind::kUInt16: w.write(integer<std::uint16_t>(j, path)); return;
    case Kind::kInt32: w.write(integer<std::int32_t>(j, path)); return;
    case Kind::kUInt32: w.write(integer<std::uint32_t>(j, path)); return;
    case Kind::kInt64: w.write(integer<std::int64_t>(j, path)); return;
    case Kind::kUInt64: w.write(integer<std::uint64_t>(j, path)); return;
    case Kind::kFloat32: w.write(static_cast<float>(real(j, path))); return;
    case Kind::kFloat64: w.write(real(j, path)); return;
    case Kind::kString: {
      if (!j.is_null() && !j.is_string()) wrongJson(path, "a string", j);
      static const std::string kEmpty;
      const std::string& s = j.is_string() ? j.get_ref<const std::string&>() : kEmpty;
      if (t.bound && s.size() > t.bound)
        throw Error(path.name() + ": string longer than its bound " + std::to_string(t.bound));
      w.write(static_cast<std::uint32_t>(s.size() + 1));
      w.bytes(s.c_str(), s.size() + 1);
      return;
    }
    case Kind::kEnum: {
      std::uint32_t idx = 0;
      if (j.is_string()) {
        auto it = std::find(t.enumerators.begin(), t.enumerators.end(), j.get<std::string>());
        if (it == t.enumerators.end()) throw Error(path.name() + ": '" + j.get<std::string>() + "' is not a " + t.name);
        idx = static_cast<std::uint32_t>(it - t.enumerators.begin());
      } else if (!j.is_null()) {
        idx = integer<std::uint32_t>(j, path);
        if (idx >= t.enumerators.size()) throw Error(path.name() + ": " + std::to_string(idx) + " is not a " + t.name);
      }
      w.write(idx);
      return;
    }
    case Kind::kStruct: {
      if (!j.is_null() && !j.is_object()) wrongJson(path, "an object", j);
      if (j.is_object()) {
        for (const auto& [key, _] : j.items()) {
          if (std::none_of(t.members.begin(), t.members.end(), [&](const Member& m) { return m.name == key; })) {
            throw Error(join(path.str(), key) + ": " + t.name + " has no member '" + key + "'");
          }
        }
      }
      for (const auto& m : t.members) {
        const nlohmann::json* member = nullptr;
        if (j.is_object()) {
          if (auto it = j.find(m.name); it != j.end()) member = &*it;
        } else if (mode != EncodeMode::kStrict) {
          member = &kNull;  // null struct: every member zero (reached only outside strict mode)
        }
        writeValue(w, *m.type, member, path.child(m.name), mode);
      }
      return;
    }
    case Kind::kSequence:
    case Kind::kArray: {
      if (!j.is_null() && !j.is_array()) wrongJson(path, "an array", j);
      const std::size_t n = j.is_array() ? j.size() : 0;
      if (t.kind == Kind::kArray && n != t.bound && !j.is_null()) {
        throw Error(path.name() + ": array needs exactly " + std::to_string(t.bound) + " elements, got " +
                    std::to_string(n));
      }
      if (t.kind == Kind::kSequence) {
        if (t.bound && n > t.bound) throw Error(path.name() + ": more than " + std::to_string(t.bound) + " elements");
        w.write(static_cast<std::uint32_t>(n));
      }
      const std::size_t count = t.kind == Kind::kArray ? t.bound : n;
      w.reserve(count * std::max<std::size_t>(1, primitiveSize(t.element->kind)));
      for (std::size_t i = 0; i < count; ++i) {
        // A null fixed array: its elements are zero like absent members.
        const nlohmann::json* e = i < n ? &j[i] : nullptr;
        writeValue(w, *t.element, e, path.at(i), mode);
      }
      return;
    }
  }
}

}  // namespace

nlohmann::json decode(const Type& type, const std::uint8_t* data, std::size_t size, std::size_t max_array) {
  Reader r(data, size);
  return readValue(r, type, "", true, max_array);
}

std::string validate(const Type& type, const std::uint8_t* data, std::size_t size) {
  try {
    Reader r(data, size);
    readValue(r, type, "", false, 0);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

Result<std::size_t> sampleSize(const Type& type, const std::uint8_t* data, std::size_t size) {
  try {
    Reader r(data, size);
    readValue(r, type, "", false, 0);
    return Result<std::size_t>::ok(size - r.left());
  } catch (const Error& e) {
    return Result<std::size_t>::fail(e.what());
  }
}

std::vector<std::uint8_t> encode(const Type& type, const nlohmann::json& value, EncodeMode mode) {
  Writer w;
  writeValue(w, type, &value, Path{}, mode);
  return w.take();
}

nlohmann::json randomValue(const Type& t, std::mt19937_64& rng, std::size_t max_sequence) {
  auto uni = [&](std::int64_t lo, std::int64_t hi) { return std::uniform_int_distribution<std::int64_t>(lo, hi)(rng); };
  switch (t.kind) {
    case Kind::kBool: return uni(0, 1) == 1;
    case Kind::kOctet:
    case Kind::kUInt8: return uni(0, 255);
    case Kind::kChar: return std::string(1, static_cast<char>(uni('a', 'z')));
    case Kind::kInt8: return uni(-128, 127);
    case Kind::kInt16: return uni(-32768, 32767);
    case Kind::kUInt16: return uni(0, 65535);
    case Kind::kInt32: return uni(std::numeric_limits<std::int32_t>::min(), std::numeric_limits<std::int32_t>::max());
    case Kind::kUInt32: return uni(0, std::numeric_limits<std::uint32_t>::max());
    case Kind::kInt64: return uni(std::numeric_limits<std::int64_t>::min(), std::numeric_limits<std::int64_t>::max());
    case Kind::kUInt64: return static_cast<std::uint64_t>(rng());
    case Kind::kFloat32:
      return static_cast<double>(static_cast<float>(std::uniform_real_distribution<double>(-1e3, 1e3)(rng)));
    case Kind::kFloat64: return std::uniform_real_distribution<double>(-1e6, 1e6)(rng);
    case Kind::kString: {
      std::string s(static_cast<std::size_t>(uni(0, 12)), 'x');
      for (auto& c : s) c = static_cast<char>(uni('a', 'z'));
      return s;
    }
    case Kind::kEnum:
      return t.enumerators[static_cast<std::size_t>(uni(0, static_cast<std::int64_t>(t.enumerators.size()) - 1))];
    case Kind::kStruct: {
      nlohmann::json o = nlohmann::json::object();
      for (const auto& m : t.members) o[m.name] = randomValue(*m.type, rng, max_sequence);
      return o;
    }
    case Kind::kSequence:
    case Kind::kArray: {
      std::size_t n =
          t.kind == Kind::kArray ? t.bound : static_cast<std::size_t>(uni(0, static_cast<std::int64_t>(max_sequence)));
      if (t.kind == Kind::kSequence && t.bound) n = std::min<std::size_t>(n, t.bound);
      nlohmann::json a = nlohmann::json::array();
      for (std::size_t i = 0; i < n; ++i) a.push_back(randomValue(*t.element, rng, max_sequence));
      return a;
    }
  }
  return nullptr;
}

}  // namespace ece::idl
