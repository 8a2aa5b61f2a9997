#include "snell/image/image_io.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <jpeglib.h>
#include <png.h>
#include <stb/stb_image.h>  // implemented in stb_impl.cpp
#include <stb/stb_image_write.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <vector>

#include "snell/scene/render_options.h"
#include "snell/util/memory_limit.h"

extern "C" unsigned char* snell_stbi_write_png_to_mem(const unsigned char* pixels,
                                                      int stride, int x, int y, int n,
                                                      int* out_len);

namespace snell {
namespace fs = std::filesystem;

double srgb_encode(double v) {
    v = std::clamp(v, 0.0, 1.0);
    return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055;
}

double srgb_decode(double e) {
    return e <= 0.04045 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 2.4);
}

namespace {
unsigned char to_srgb8_exact(double linear) {
    if (!(linear > 0)) return 0;  // also NaN
    return static_cast<unsigned char>(std::lround(srgb_encode(linear) * 255));
}

// For each code k in 1..255, the least positive double that to_srgb8_exact maps to k or
// above (found by bisection on the bits, which order positive doubles): the code of x is
// then the number of thresholds at or below x, exactly the direct computation's, without
// its pow (a 1920x1440 image asks for 8.3 million of them).
struct SrgbThresholds {
    double t[256];
    SrgbThresholds() {
        t[0] = 0;
        for (int k = 1; k < 256; ++k) {
            uint64_t lo = 0, hi = std::bit_cast<uint64_t>(1.0);  // code(1.0) = 255
            while (hi - lo > 1) {
                uint64_t mid = lo + (hi - lo) / 2;
                if (to_srgb8_exact(std::bit_cast<double>(mid)) >= k)
                    hi = mid;
                else
                    lo = mid;
            }
            t[k] = std::bit_cast<double>(hi);
        }
    }
};
}  // namespace

unsigned char to_srgb8(double linear) {
    static const SrgbThresholds th;
    if (!(linear > 0)) return 0;  // also NaN
    if (linear >= 1) return 255;
    // The last threshold <= linear, by binary search over the 256.
    int k = 0;
    for (int step = 128; step > 0; step /= 2)
        if (th.t[k + step] <= linear) k += step;
    return static_cast<unsigned char>(k);
}

std::string image_format_for(const std::string& path) {
    std::string ext = fs::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
    if (ext == ".png" || ext == ".exr" || ext == ".pfm" || ext == ".ppm")
        return ext.substr(1);
    return "";
}

namespace {

// Before decoding: an image must have pixels, and its decoded form (the pixels and one
// decoding buffer of floats) must fit the memory limit.
// The temporary file being written, for remove_partial_output(): a fixed buffer, since
// a signal handler may only read it.
char g_partial[4096];
std::atomic<bool> g_partial_set{false};

void check_image_size(const std::string& path, int64_t width, int64_t height) {
    if (width <= 0 || height <= 0)
        throw ImageError("cannot read image '" + path + "': it has no pixels (" +
                         std::to_string(width) + "x" + std::to_string(height) + ")");
    if (width > kMaxImageSide || height > kMaxImageSide || width * height > kMaxPixels)
        throw ImageError("cannot read image '" + path + "': " + std::to_string(width) +
                         "x" + std::to_string(height) +
                         " is larger than snell's limit (65536 on a side, 2^28 pixels)");
    std::string m = over_memory_limit(
        uint64_t(width) * uint64_t(height) * (sizeof(Color) + 3 * sizeof(float)),
        "the image '" + path + "' (" + std::to_string(width) + "x" +
            std::to_string(height) + ")");
    if (!m.empty()) throw ImageError(m);
}

std::vector<unsigned char> srgb_bytes(const Image& film,
                                      const DisplayTransform& display) {
    std::vector<unsigned char> b(film.pixels.size() * 3);
    for (size_t i = 0; i < film.pixels.size(); ++i) {
        Color d = display.apply(film.pixels[i]);
        for (int c = 0; c < 3; ++c) b[i * 3 + c] = to_srgb8(d[c]);
    }
    return b;
}

void write_binary(const std::string& path, const std::string& header, const void* data,
                  size_t bytes) {
    errno = 0;
    std::ofstream f(path, std::ios::binary);
    f << header;
    f.write(static_cast<const char*>(data), static_cast<std::streamsize>(bytes));
    f.close();
    if (!f)
        throw ImageError("cannot write '" + path +
                         "': " + (errno ? std::strerror(errno) : "write failed"));
}

void write_pfm(const Image& film, const std::string& path, int channels = 3) {
    // Bottom row first; a negative scale means little-endian.
    std::vector<float> data;
    data.reserve(film.pixels.size() * channels);
    for (int y = film.height - 1; y >= 0; --y)
        for (int x = 0; x < film.width; ++x)
            for (int c = 0; c < channels; ++c)
                data.push_back(static_cast<float>(film.at(x, y)[c]));
    std::string header = std::string(channels == 1 ? "Pf" : "PF") + "\n" +
                         std::to_string(film.width) + " " + std::to_string(film.height) +
                         "\n-1.0\n";
    write_binary(path, header, data.data(), data.size() * sizeof(float));
}

void write_exr(const Image& film, const std::string& path,
               const std::vector<ImageLayer>& layers) {
    // One float plane per channel: R, G, B, then each layer's "layer.X" channels.
    std::vector<std::pair<std::string, std::vector<float>>> planes;
    auto add = [&](const std::string& name, const Image& im, int c) {
        std::vector<float> v(im.pixels.size());
        for (size_t i = 0; i < im.pixels.size(); ++i)
            v[i] = static_cast<float>(im.pixels[i][c]);
        planes.emplace_back(name, std::move(v));
    };
    const char* names[3] = {"R", "G", "B"};
    for (int c = 0; c < 3; ++c) add(names[c], film, c);
    for (const ImageLayer& l : layers)
        for (size_t c = 0; c < l.channels.size(); ++c)
            add(l.name + "." + l.channels[c], l.image, static_cast<int>(c));
    try {
        Imf::Header header(film.width, film.height);
        Imf::FrameBuffer fb;
        for (auto& [name, v] : planes) {
            header.channels().insert(name, Imf::Channel(Imf::FLOAT));
            fb.insert(name, Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(v.data()),
                                       sizeof(float), sizeof(float) * film.width));
        }
        Imf::OutputFile file(path.c_str(), header);
        file.setFrameBuffer(fb);
        file.writePixels(film.height);
    } catch (const std::exception& e) {
        throw ImageError("cannot write '" + path + "': " + e.what());
    }
}

Image read_exr_channels(const std::string& path, const std::vector<std::string>& names) {
    try {
        Imf::InputFile file(path.c_str());
        Imath::Box2i dw = file.header().dataWindow();
        check_image_size(path, int64_t(dw.max.x) - dw.min.x + 1,
                         int64_t(dw.max.y) - dw.min.y + 1);
        Image im;
        im.width = dw.max.x - dw.min.x + 1;
        im.height = dw.max.y - dw.min.y + 1;
        std::vector<float> ch[3];
        Imf::FrameBuffer fb;
        for (size_t c = 0; c < names.size() && c < 3; ++c) {
            ch[c].assign(size_t(im.width) * im.height, 0.f);
            // Slice::Make places the data window's origin without forming a pointer
            // outside the buffer (the usual `data - origin` is undefined for a window
            // far from 0, which the image fuzzer found).
            fb.insert(names[c], Imf::Slice::Make(Imf::FLOAT, ch[c].data(), dw));
        }
        file.setFrameBuffer(fb);
        file.readPixels(dw.min.y, dw.max.y);
        im.pixels.resize(size_t(im.width) * im.height);
        for (size_t i = 0; i < im.pixels.size(); ++i)
            im.pixels[i] = {ch[0].empty() ? 0 : ch[0][i], ch[1].empty() ? 0 : ch[1][i],
                            ch[2].empty() ? 0 : ch[2][i]};
        return im;
    } catch (const std::exception& e) {
        throw ImageError("cannot read '" + path + "': " + e.what());
    }
}

Image read_exr(const std::string& path) {
    try {
        Imf::InputFile file(path.c_str());
        Imath::Box2i dw = file.header().dataWindow();
        check_image_size(path, int64_t(dw.max.x) - dw.min.x + 1,
                         int64_t(dw.max.y) - dw.min.y + 1);
        Image im;
        im.width = dw.max.x - dw.min.x + 1;
        im.height = dw.max.y - dw.min.y + 1;
        std::vector<float> rgb[3];
        Imf::FrameBuffer fb;
        const char* names[3] = {"R", "G", "B"};
        for (int c = 0; c < 3; ++c) {
            rgb[c].assign(size_t(im.width) * im.height, 0.f);
            fb.insert(names[c], Imf::Slice::Make(Imf::FLOAT, rgb[c].data(), dw));
        }
        file.setFrameBuffer(fb);
        file.readPixels(dw.min.y, dw.max.y);
        im.pixels.resize(rgb[0].size());
        for (size_t i = 0; i < im.pixels.size(); ++i)
            im.pixels[i] = {rgb[0][i], rgb[1][i], rgb[2][i]};
        return im;
    } catch (const std::exception& e) {
        throw ImageError("cannot read '" + path + "': " + e.what());
    }
}

// A PFM layer through its own temporary file.
void write_image_layer_pfm(const ImageLayer& l, const fs::path& target) {
    fs::path tmp = target.parent_path() / (".snell-" + std::to_string(::getpid()) + "-" +
                                           target.filename().string() + ".tmp");
    try {
        write_pfm(l.image, tmp.string(), l.channels.size() == 1 ? 1 : 3);
        std::error_code ec;
        fs::rename(tmp, target, ec);
        if (ec)
            throw ImageError("cannot write '" + target.string() + "': " + ec.message());
    } catch (...) {
        std::error_code ec;
        fs::remove(tmp, ec);
        throw;
    }
}

}  // namespace

PartialOutput::PartialOutput(const std::string& path) {
    g_partial_set.store(false);
    if (path.size() >= sizeof g_partial) return;  // too long to keep: left alone
    std::memcpy(g_partial, path.c_str(), path.size() + 1);
    g_partial_set.store(true);
}

PartialOutput::~PartialOutput() { g_partial_set.store(false); }

void remove_partial_output() noexcept {
    if (g_partial_set.exchange(false)) ::unlink(g_partial);
}

std::vector<std::string> exr_channels(const std::string& path) {
    try {
        Imf::InputFile file(path.c_str());
        std::vector<std::string> out;
        for (auto it = file.header().channels().begin();
             it != file.header().channels().end(); ++it)
            out.emplace_back(it.name());
        return out;
    } catch (const std::exception& e) {
        throw ImageError("cannot read '" + path + "': " + e.what());
    }
}

Image read_exr_layer(const std::string& path, const std::string& layer,
                     const std::vector<std::string>& channels) {
    std::vector<std::string> names;
    for (const auto& c : channels) names.push_back(layer + "." + c);
    return read_exr_channels(path, names);
}

void write_image(const Image& film, const std::string& path,
                 const std::vector<ImageLayer>& layers, const DisplayTransform& display) {
    std::string format = image_format_for(path);
    if (format.empty())
        throw ImageError("cannot tell the format of '" + path +
                         "': expected a .png, .exr, .pfm or .ppm extension");
    fs::path target(path);
    // Same folder, so the rename is atomic; the extension kept for the EXR library.
    fs::path tmp = target.parent_path() / (".snell-" + std::to_string(::getpid()) + "-" +
                                           target.filename().string() + ".tmp." + format);
    PartialOutput partial(tmp.string());
    try {
        if (format == "png") {
            auto bytes = srgb_bytes(film, display);
            // Encoded in memory and written by us: stbi_write_png ignores write errors.
            int len = 0;
            std::unique_ptr<unsigned char, void (*)(void*)> png(
                snell_stbi_write_png_to_mem(bytes.data(), film.width * 3, film.width,
                                            film.height, 3, &len),
                std::free);
            if (!png) throw ImageError("cannot write '" + path + "': out of memory");
            write_binary(tmp.string(), "", png.get(), size_t(len));
        } else if (format == "ppm") {
            auto bytes = srgb_bytes(film, display);
            std::string header = "P6\n" + std::to_string(film.width) + " " +
                                 std::to_string(film.height) + "\n255\n";
            write_binary(tmp.string(), header, bytes.data(), bytes.size());
        } else if (format == "pfm") {
            write_pfm(film, tmp.string());
        } else {
            write_exr(film, tmp.string(), layers);
        }
        std::error_code ec;
        fs::rename(tmp, target, ec);
        if (ec) throw ImageError("cannot write '" + path + "': " + ec.message());
        if (format == "pfm") {
            // Each layer beside the image: out.pfm -> out.albedo.pfm.
            for (const ImageLayer& l : layers) {
                fs::path lp = target;
                lp.replace_extension("." + l.name + ".pfm");
                write_image_layer_pfm(l, lp);
            }
        }
    } catch (const ImageError& e) {
        // Named by the file asked for, not the temporary one.
        std::error_code ec;
        fs::remove(tmp, ec);
        std::string m = e.what();
        for (size_t at; (at = m.find(tmp.string())) != std::string::npos;)
            m.replace(at, tmp.string().size(), path);
        throw ImageError(m);
    } catch (...) {
        std::error_code ec;
        fs::remove(tmp, ec);
        throw;
    }
}

// The format of an image file from its first bytes: "png", "jpeg", "hdr", "exr" or "".
std::string sniff_image_format(const std::string& path) {
    char head[10] = {};
    std::ifstream f(path, std::ios::binary);
    f.read(head, sizeof head);
    std::string h(head, static_cast<size_t>(f.gcount()));
    if (h.rfind("\x89PNG\r\n\x1a\n", 0) == 0) return "png";
    if (h.rfind("\xff\xd8\xff", 0) == 0) return "jpeg";
    if (h.rfind("#?RADIANCE", 0) == 0 || h.rfind("#?RGBE", 0) == 0) return "hdr";
    if (h.rfind(std::string("\x76\x2f\x31\x01", 4), 0) == 0) return "exr";
    return "";
}

namespace {

// PNG through libpng's simplified API: any bit depth, palette, grey or alpha, as 8-bit
// RGBA (alpha dropped, as before); gAMA/sRGB/iCCP chunks are honoured by libpng. `head`
// holds the file's first bytes (at least 24 when it has them): the size is read from
// the IHDR chunk that must open the file, so that the memory limit is checked before
// libpng reads on. `begin` starts libpng on the file or the bytes.
std::vector<unsigned char> read_png_with(const std::string& path,
                                         const unsigned char* head, size_t head_size,
                                         const std::function<int(png_image*)>& begin,
                                         int* width, int* height,
                                         std::vector<unsigned char>* alpha = nullptr) {
    if (head_size >= 24 && std::memcmp(head + 12, "IHDR", 4) == 0) {
        auto be32 = [&](int at) {
            return (int64_t(head[at]) << 24) | (int64_t(head[at + 1]) << 16) |
                   (int64_t(head[at + 2]) << 8) | int64_t(head[at + 3]);
        };
        check_image_size(path, be32(16), be32(20));
    }
    png_image png;
    std::memset(&png, 0, sizeof png);
    png.version = PNG_IMAGE_VERSION;
    if (!begin(&png))
        throw ImageError("cannot read image '" + path + "': " + png.message);
    struct Free {
        png_image* p;
        ~Free() { png_image_free(p); }
    } release{&png};
    check_image_size(path, png.width, png.height);
    png.format = PNG_FORMAT_RGBA;
    // PNG_IMAGE_SIZE computes in 32 bits; the size check above keeps it from wrapping.
    std::vector<unsigned char> rgba(size_t(png.width) * size_t(png.height) * 4);
    if (!png_image_finish_read(&png, nullptr, rgba.data(), 0, nullptr))
        throw ImageError("cannot read image '" + path + "': " + png.message);
    *width = static_cast<int>(png.width);
    *height = static_cast<int>(png.height);
    std::vector<unsigned char> rgb(size_t(*width) * size_t(*height) * 3);
    for (size_t i = 0, n = rgb.size() / 3; i < n; ++i)
        for (int c = 0; c < 3; ++c) rgb[i * 3 + c] = rgba[i * 4 + c];
    if (alpha) {
        alpha->resize(rgb.size() / 3);
        for (size_t i = 0; i < alpha->size(); ++i) (*alpha)[i] = rgba[i * 4 + 3];
    }
    return rgb;
}

std::vector<unsigned char> read_png(const std::string& path, int* width, int* height) {
    unsigned char h[24];
    std::ifstream f(path, std::ios::binary);
    f.read(reinterpret_cast<char*>(h), sizeof h);
    return read_png_with(
        path, h, static_cast<size_t>(f.gcount()),
        [&](png_image* png) { return png_image_begin_read_from_file(png, path.c_str()); },
        width, height);
}

// JPEG through libjpeg-turbo: its errors long-jump back here (nothing with a destructor
// is created between the setjmp and the decoder's calls).
struct JpegError {
    jpeg_error_mgr mgr;
    std::jmp_buf jump;
    char message[JMSG_LENGTH_MAX];
};
extern "C" void jpeg_fail(j_common_ptr info) {
    JpegError* e = reinterpret_cast<JpegError*>(info->err);
    (*info->err->format_message)(info, e->message);
    std::longjmp(e->jump, 1);
}
extern "C" void jpeg_quiet(j_common_ptr, int) {}

// Returns an empty string on success, or the decoder's reason; throws ImageError for a
// size past snell's limits.
// `file` null: the decoder reads the `size` bytes at `bytes`.
std::string decode_jpeg(std::FILE* file, const unsigned char* bytes, size_t size,
                        const std::string& path, int* width, int* height,
                        std::vector<unsigned char>* rgb) {
    jpeg_decompress_struct info;
    JpegError err;
    info.err = jpeg_std_error(&err.mgr);
    err.mgr.error_exit = jpeg_fail;
    err.mgr.emit_message = jpeg_quiet;
    if (setjmp(err.jump)) {
        jpeg_destroy_decompress(&info);
        return err.message;
    }
    jpeg_create_decompress(&info);
    if (file)
        jpeg_stdio_src(&info, file);
    else
        jpeg_mem_src(&info, bytes, static_cast<unsigned long>(size));
    jpeg_read_header(&info, TRUE);
    // The size checked and the pixels allocated before the decoder allocates anything
    // the size decides; what throws here (a located ImageError, bad_alloc) destroys the
    // decoder first, and leaves no C++ object alive for a later long jump to skip.
    try {
        check_image_size(path, info.image_width, info.image_height);
        rgb->resize(size_t(info.image_width) * info.image_height * 3);
    } catch (...) {
        jpeg_destroy_decompress(&info);
        throw;
    }
    *width = static_cast<int>(info.image_width);
    *height = static_cast<int>(info.image_height);
    info.out_color_space = JCS_RGB;
    jpeg_start_decompress(&info);
    while (info.output_scanline < info.output_height) {
        JSAMPROW row = rgb->data() + size_t(info.output_scanline) * size_t(*width) * 3;
        jpeg_read_scanlines(&info, &row, 1);
    }
    jpeg_finish_decompress(&info);
    jpeg_destroy_decompress(&info);
    return "";
}

std::vector<unsigned char> read_jpeg(const std::string& path, int* width, int* height) {
    errno = 0;
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"),
                                                      std::fclose);
    if (!f) throw ImageError("cannot read image '" + path + "': " + std::strerror(errno));
    std::vector<unsigned char> rgb;
    std::string why = decode_jpeg(f.get(), nullptr, 0, path, width, height, &rgb);
    if (!why.empty()) throw ImageError("cannot read image '" + path + "': " + why);
    return rgb;
}

Image from_rgb8(Image im, const std::vector<unsigned char>& data, bool srgb) {
    double lut[256];
    for (int i = 0; i < 256; ++i) lut[i] = srgb ? srgb_decode(i / 255.0) : i / 255.0;
    im.pixels.resize(size_t(im.width) * im.height);
    for (size_t i = 0; i < im.pixels.size(); ++i)
        im.pixels[i] = {lut[data[i * 3]], lut[data[i * 3 + 1]], lut[data[i * 3 + 2]]};
    return im;
}

}  // namespace

Image read_image(const std::string& path, bool srgb) {
    // Only the formats snell documents reach a decoder (stb_image would also try GIF,
    // PSD, PIC, TGA...: code no scene needs, and more to go wrong on hostile input).
    std::string format = sniff_image_format(path);
    if (format.empty()) {
        std::ifstream probe(path, std::ios::binary);
        throw ImageError("cannot read image '" + path + "': " +
                         (probe ? "not a PNG, JPEG, Radiance HDR or OpenEXR file"
                                : std::string(std::strerror(errno))));
    }
    if (format == "exr") return read_exr(path);
    Image im;
    if (format == "hdr") {
        int n = 0;
        if (!stbi_info(path.c_str(), &im.width, &im.height, &n))
            throw ImageError("cannot read image '" + path +
                             "': " + stbi_failure_reason());
        check_image_size(path, im.width, im.height);
        std::unique_ptr<float, void (*)(void*)> data(
            stbi_loadf(path.c_str(), &im.width, &im.height, &n, 3), stbi_image_free);
        if (!data)
            throw ImageError("cannot read image '" + path +
                             "': " + stbi_failure_reason());
        im.pixels.resize(size_t(im.width) * im.height);
        for (size_t i = 0; i < im.pixels.size(); ++i)
            im.pixels[i] = {data.get()[i * 3], data.get()[i * 3 + 1],
                            data.get()[i * 3 + 2]};
        return im;
    }
    std::vector<unsigned char> data = format == "png"
                                          ? read_png(path, &im.width, &im.height)
                                          : read_jpeg(path, &im.width, &im.height);
    return from_rgb8(std::move(im), data, srgb);
}

Image decode_alpha(const std::vector<unsigned char>& bytes, const std::string& name) {
    static const unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    if (bytes.size() < 8 || std::memcmp(bytes.data(), kPng, 8) != 0) {
        Image im = decode_image(bytes, name, false);  // JPEG: opaque everywhere
        for (Color& c : im.pixels) c = Color(1);
        return im;
    }
    Image im;
    std::vector<unsigned char> alpha;
    read_png_with(
        name, bytes.data(), bytes.size(),
        [&](png_image* png) {
            return png_image_begin_read_from_memory(png, bytes.data(), bytes.size());
        },
        &im.width, &im.height, &alpha);
    im.pixels.resize(alpha.size());
    for (size_t i = 0; i < alpha.size(); ++i) im.pixels[i] = Color(alpha[i] / 255.0);
    return im;
}

Image decode_image(const std::vector<unsigned char>& bytes, const std::string& name,
                   bool srgb) {
    static const unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    Image im;
    std::vector<unsigned char> data;
    if (bytes.empty())
        throw ImageError("cannot read image '" + name + "': it is missing or empty");
    if (bytes.size() >= 8 && std::memcmp(bytes.data(), kPng, 8) == 0) {
        data = read_png_with(
            name, bytes.data(), bytes.size(),
            [&](png_image* png) {
                return png_image_begin_read_from_memory(png, bytes.data(), bytes.size());
            },
            &im.width, &im.height);
    } else if (bytes.size() >= 3 && bytes[0] == 0xff && bytes[1] == 0xd8 &&
               bytes[2] == 0xff) {
        std::string why = decode_jpeg(nullptr, bytes.data(), bytes.size(), name,
                                      &im.width, &im.height, &data);
        if (!why.empty()) throw ImageError("cannot read image '" + name + "': " + why);
    } else {
        throw ImageError("cannot read image '" + name + "': not a PNG or JPEG image");
    }
    return from_rgb8(std::move(im), data, srgb);
}

}  // namespace snell
