// PLY (Turk 1994): a text header of elements and properties, then the data in ASCII,
// binary_little_endian or binary_big_endian. We read vertex x/y/z, nx/ny/nz and u/v
// (or s/t, texture_u/texture_v) and face vertex_indices (or vertex_index) lists; other
// elements and properties are skipped. A gzip-compressed file is read the same.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>

#include "snell/io/compressed.h"
#include "snell/io/mesh_io.h"

namespace snell {
namespace {

enum class Type { kI8, kU8, kI16, kU16, kI32, kU32, kF32, kF64, kNone };

Type parse_type(const std::string& s) {
    if (s == "char" || s == "int8") return Type::kI8;
    if (s == "uchar" || s == "uint8") return Type::kU8;
    if (s == "short" || s == "int16") return Type::kI16;
    if (s == "ushort" || s == "uint16") return Type::kU16;
    if (s == "int" || s == "int32") return Type::kI32;
    if (s == "uint" || s == "uint32") return Type::kU32;
    if (s == "float" || s == "float32") return Type::kF32;
    if (s == "double" || s == "float64") return Type::kF64;
    return Type::kNone;
}

int type_size(Type t) {
    switch (t) {
        case Type::kI8:
        case Type::kU8:
            return 1;
        case Type::kI16:
        case Type::kU16:
            return 2;
        case Type::kI32:
        case Type::kU32:
        case Type::kF32:
            return 4;
        case Type::kF64:
            return 8;
        default:
            return 0;
    }
}

struct Property {
    std::string name;
    Type type = Type::kNone;
    Type count_type = Type::kNone;  // list properties only
    bool is_list() const { return count_type != Type::kNone; }
};

struct Element {
    std::string name;
    uint64_t count = 0;
    std::vector<Property> props;
};

enum class Format { kAscii, kLittle, kBig };

// A value read from the data, for messages: integers as integers.
std::string number(double v) {
    if (std::isnan(v)) return "NaN";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    if (v == std::floor(v) && std::abs(v) < 1e15)
        return std::to_string(static_cast<long long>(v));
    std::ostringstream o;
    o << v;
    return o.str();
}

class Reader {
  public:
    Reader(std::istream& in, Format f, std::string name)
        : in_(in), format_(f), name_(std::move(name)) {}

    double read(Type t) {
        if (format_ == Format::kAscii) {
            double v;
            if (!(in_ >> v)) fail("expected a number in the data");
            return v;
        }
        unsigned char b[8];
        int n = type_size(t);
        if (!in_.read(reinterpret_cast<char*>(b), n)) fail("the data ends early");
        bool swap =
            (format_ == Format::kBig) == (std::endian::native == std::endian::little);
        if (swap) std::reverse(b, b + n);
        switch (t) {
            case Type::kI8:
                return static_cast<int8_t>(b[0]);
            case Type::kU8:
                return b[0];
            case Type::kI16: {
                int16_t v;
                std::memcpy(&v, b, 2);
                return v;
            }
            case Type::kU16: {
                uint16_t v;
                std::memcpy(&v, b, 2);
                return v;
            }
            case Type::kI32: {
                int32_t v;
                std::memcpy(&v, b, 4);
                return v;
            }
            case Type::kU32: {
                uint32_t v;
                std::memcpy(&v, b, 4);
                return v;
            }
            case Type::kF32: {
                float v;
                std::memcpy(&v, b, 4);
                return v;
            }
            case Type::kF64: {
                double v;
                std::memcpy(&v, b, 8);
                return v;
            }
            default:
                return 0;
        }
    }
    // The error, placed: the line of an ASCII file, the byte offset of a binary one.
    [[noreturn]] void fail(const std::string& msg) const {
        in_.clear();
        std::streamoff at = in_.tellg();
        if (at < 0) throw MeshError(name_ + ": error: " + msg);
        if (format_ != Format::kAscii)
            throw MeshError(name_ + ": error: at byte " + std::to_string(at) + ": " +
                            msg);
        // Count the lines up to where reading stopped.
        in_.seekg(0);
        long line = 1;
        char c;
        for (std::streamoff i = 0; i < at && in_.get(c); ++i) line += c == '\n';
        throw MeshError(name_ + ":" + std::to_string(line) + ": error: " + msg);
    }
    // Bytes left to read.
    uint64_t remaining() const {
        std::streampos here = in_.tellg();
        in_.seekg(0, std::ios::end);
        std::streampos end = in_.tellg();
        in_.seekg(here);
        return here < 0 || end < here ? 0 : uint64_t(end - here);
    }
    bool ascii() const { return format_ == Format::kAscii; }

  private:
    std::istream& in_;
    Format format_;
    std::string name_;
};

}  // namespace

MeshData read_ply(const std::string& path, const std::string& name) {
    // A gzip-compressed file (.ply.gz) is read from its decompressed bytes.
    std::unique_ptr<std::istream> stream;
    if (is_gzip_file(path)) {
        try {
            stream = std::make_unique<std::istringstream>(read_gzip_file(path));
        } catch (const CompressedError& e) {
            throw MeshError(name + ": error: " + e.what());
        }
    } else {
        stream = std::make_unique<std::ifstream>(path, std::ios::binary);
    }
    std::istream& in = *stream;
    if (!in)
        throw MeshError(name +
                        ": error: cannot open the mesh file: " + std::strerror(errno));
    auto header_fail = [&](int line, const std::string& msg) {
        throw MeshError(name + ":" + std::to_string(line) + ": error: " + msg);
    };
    std::string line;
    int line_no = 1;
    if (!std::getline(in, line) || (line != "ply" && line != "ply\r"))
        header_fail(1, "not a PLY file (the first line is not 'ply')");
    Format format = Format::kAscii;
    bool have_format = false;
    std::vector<Element> elements;
    for (;;) {
        if (!std::getline(in, line))
            header_fail(line_no, "the header has no 'end_header'");
        ++line_no;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        std::istringstream ls(line);
        std::string word;
        ls >> word;
        if (word == "end_header") break;
        if (word == "comment" || word == "obj_info" || word.empty()) continue;
        if (word == "format") {
            std::string f, version;
            ls >> f >> version;
            if (f == "ascii")
                format = Format::kAscii;
            else if (f == "binary_little_endian")
                format = Format::kLittle;
            else if (f == "binary_big_endian")
                format = Format::kBig;
            else
                header_fail(line_no, "unknown format '" + f + "'");
            have_format = true;
        } else if (word == "element") {
            Element e;
            long long count = -1;
            ls >> e.name >> count;
            if (e.name.empty() || count < 0)
                header_fail(line_no, "expected 'element NAME COUNT'");
            e.count = static_cast<uint64_t>(count);
            elements.push_back(e);
        } else if (word == "property") {
            if (elements.empty()) header_fail(line_no, "a property before any element");
            Property p;
            std::string t;
            ls >> t;
            if (t == "list") {
                std::string ct, it;
                ls >> ct >> it >> p.name;
                p.count_type = parse_type(ct);
                p.type = parse_type(it);
                if (p.count_type == Type::kNone || p.type == Type::kNone ||
                    p.name.empty())
                    header_fail(line_no, "expected 'property list COUNT_TYPE TYPE NAME'");
            } else {
                ls >> p.name;
                p.type = parse_type(t);
                if (p.type == Type::kNone || p.name.empty())
                    header_fail(line_no, "unknown property type '" + t + "'");
            }
            elements.back().props.push_back(p);
        } else {
            header_fail(line_no, "unexpected '" + word + "' in the header");
        }
    }
    if (!have_format) header_fail(line_no, "the header has no 'format' line");

    Reader rd(in, format, name);
    MeshData mesh;
    for (const Element& e : elements) {
        bool vertex = e.name == "vertex", face = e.name == "face";
        int ix = -1, iy = -1, iz = -1, inx = -1, iny = -1, inz = -1, iu = -1, iv = -1,
            ifc = -1;
        for (int i = 0; i < static_cast<int>(e.props.size()); ++i) {
            const std::string& n = e.props[i].name;
            if (n == "x") ix = i;
            if (n == "y") iy = i;
            if (n == "z") iz = i;
            if (n == "nx") inx = i;
            if (n == "ny") iny = i;
            if (n == "nz") inz = i;
            if (n == "u" || n == "s" || n == "texture_u" || n == "texture_s") iu = i;
            if (n == "v" || n == "t" || n == "texture_v" || n == "texture_t") iv = i;
            if (n == "vertex_indices" || n == "vertex_index") ifc = i;
        }
        if (vertex && (ix < 0 || iy < 0 || iz < 0))
            rd.fail("the vertex element lacks x, y or z");
        if (face && ifc < 0) rd.fail("the face element lacks vertex_indices");
        if (vertex && e.count > (uint64_t(1) << 31)) rd.fail("too many vertices");
        // What the rest of the file can hold: each item takes at least its fixed-size
        // properties' bytes (binary) or two characters a value (ASCII), so a header
        // that promises more is refused before anything is allocated for it.
        uint64_t min_bytes = 0;
        for (const Property& p : e.props)
            min_bytes += rd.ascii() ? 2 : type_size(p.is_list() ? p.count_type : p.type);
        uint64_t left = rd.remaining();
        if (min_bytes > 0 && e.count > left / min_bytes)
            rd.fail("the header declares " + std::to_string(e.count) + " " + e.name +
                    " items, but the " + std::to_string(left) +
                    " bytes left in the file hold at most " +
                    std::to_string(left / min_bytes));
        // An element without properties has no data, however many items it declares
        // (counting them up to 2^63 would never end).
        if (e.props.empty()) continue;
        bool normals = vertex && inx >= 0 && iny >= 0 && inz >= 0,
             uvs = vertex && iu >= 0 && iv >= 0;
        if (vertex) {
            mesh.positions.reserve(e.count);
            if (normals) mesh.normals.reserve(e.count);
            if (uvs) mesh.uvs.reserve(e.count);
        }
        std::vector<double> vals(e.props.size());
        std::vector<uint32_t> poly;
        for (uint64_t k = 0; k < e.count; ++k) {
            for (size_t i = 0; i < e.props.size(); ++i) {
                const Property& p = e.props[i];
                if (!p.is_list()) {
                    vals[i] = rd.read(p.type);
                    continue;
                }
                double cnt = rd.read(p.count_type);
                if (!(cnt >= 0 && cnt <= 1e6) || cnt != std::floor(cnt))
                    rd.fail("a list of " + number(cnt) + " items");
                bool keep = face && static_cast<int>(i) == ifc;
                if (keep) poly.clear();
                for (int j = 0; j < static_cast<int>(cnt); ++j) {
                    double v = rd.read(p.type);
                    if (keep) {
                        if (!(v >= 0 && v < double(mesh.positions.size())) ||
                            v != std::floor(v))
                            rd.fail("face " + std::to_string(k) + " names vertex " +
                                    number(v) + ", but there are " +
                                    std::to_string(mesh.positions.size()) + " vertices");
                        poly.push_back(static_cast<uint32_t>(v));
                    }
                }
            }
            if (vertex) {
                mesh.positions.emplace_back(vals[ix], vals[iy], vals[iz]);
                if (!is_finite(mesh.positions.back()))
                    rd.fail("vertex " + std::to_string(k) + " is not finite");
                if (normals) mesh.normals.emplace_back(vals[inx], vals[iny], vals[inz]);
                if (uvs) mesh.uvs.push_back({vals[iu], vals[iv]});
            } else if (face) {
                for (size_t j = 2; j < poly.size(); ++j)
                    mesh.indices.push_back({poly[0], poly[j - 1], poly[j]});
            }
        }
    }
    return mesh;
}

}  // namespace snell
