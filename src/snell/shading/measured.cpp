#include "snell/shading/measured.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>

#include "snell/scene/input_error.h"
#include "snell/shading/bxdf.h"
#include "snell/spectrum/spectrum.h"
#include "snell/util/memory_limit.h"

namespace snell {

namespace {

constexpr uint8_t kUInt8 = 1, kFloat32 = 10;

size_t type_size(uint8_t dtype) {
    static const size_t sizes[] = {0, 1, 1, 2, 2, 4, 4, 8, 8, 2, 4, 8};
    return dtype < 12 ? sizes[dtype] : 0;
}

[[noreturn]] void fail(const std::string& path, const std::string& message) {
    throw InputError(path + ": error: " + message);
}

// Little-endian reads from the file's bytes, each checked against its end.
struct Reader {
    const std::vector<uint8_t>& bytes;
    const std::string& path;
    size_t at = 0;
    template <typename T>
    T get(const char* what) {
        if (bytes.size() - at < sizeof(T))
            fail(path, "tensor file truncated in " + std::string(what) + " at byte " +
                           std::to_string(at));
        T v;
        std::memcpy(&v, bytes.data() + at, sizeof(T));
        at += sizeof(T);
        return v;
    }
};

// The RGL parameterization of the unit square: u = sqrt(theta / (pi / 2)) spends its
// resolution near the normal, v = phi / (2 pi) + 1/2.
double theta_to_u(double theta) { return std::sqrt(theta * (2 / kPi)); }
double phi_to_u(double phi) { return phi * (0.5 / kPi) + 0.5; }
double u_to_theta(double u) { return u * u * (kPi / 2); }
double u_to_phi(double u) { return (2 * u - 1) * kPi; }

double theta_of(const Vector3& w) { return std::acos(std::clamp(w.z, -1.0, 1.0)); }
double phi_of(const Vector3& w) { return std::atan2(w.y, w.x); }

}  // namespace

TensorFields read_tensor_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    if (!in) fail(path, "cannot open the file: " + std::string(std::strerror(errno)));
    std::streamoff size = in.tellg();
    if (size < 0) fail(path, "cannot read the file");
    check_memory(uint64_t(size), path);
    std::vector<uint8_t> bytes(static_cast<size_t>(size));
    in.seekg(0);
    if (size > 0 && !in.read(reinterpret_cast<char*>(bytes.data()), size))
        fail(path, "cannot read the file");
    static const char kMagic[12] = "tensor_file";
    if (bytes.size() < 18 || std::memcmp(bytes.data(), kMagic, 12) != 0)
        fail(path, "not a tensor file (it must begin with \"tensor_file\")");
    if (bytes[12] != 1 || bytes[13] != 0)
        fail(path, "tensor file version " + std::to_string(bytes[12]) + "." +
                       std::to_string(bytes[13]) + " is not supported (only 1.0)");
    Reader r{bytes, path, 14};
    uint32_t n_fields = r.get<uint32_t>("the field count");
    TensorFields fields;
    for (uint32_t f = 0; f < n_fields; ++f) {
        uint16_t name_length = r.get<uint16_t>("a field's name");
        if (bytes.size() - r.at < name_length)
            fail(path, "tensor file truncated in field " + std::to_string(f) + "'s name");
        std::string name(reinterpret_cast<const char*>(bytes.data() + r.at), name_length);
        r.at += name_length;
        uint16_t ndim = r.get<uint16_t>("a field's rank");
        uint8_t dtype = r.get<uint8_t>("a field's type");
        uint64_t offset = r.get<uint64_t>("a field's offset");
        if (type_size(dtype) == 0)
            fail(path, "field '" + name + "' has an unknown type code " +
                           std::to_string(dtype));
        TensorField field;
        field.dtype = dtype;
        uint64_t total = type_size(dtype);
        for (uint16_t d = 0; d < ndim; ++d) {
            uint64_t n = r.get<uint64_t>("a field's shape");
            field.shape.push_back(n);
            if (n != 0 && total > bytes.size() / n)
                fail(path, "field '" + name + "' is larger than the file");
            total *= n;
        }
        if (offset > bytes.size() || total > bytes.size() - offset)
            fail(path, "field '" + name + "' extends past the end of the file (" +
                           std::to_string(total) + " bytes at byte " +
                           std::to_string(offset) + ")");
        field.data.assign(bytes.begin() + std::ptrdiff_t(offset),
                          bytes.begin() + std::ptrdiff_t(offset + total));
        fields.emplace_back(std::move(name), std::move(field));
    }
    return fields;
}

bool write_tensor_file(const std::string& path, const TensorFields& fields) {
    std::vector<uint8_t> out;
    auto put = [&](const void* p, size_t n) {
        const uint8_t* b = static_cast<const uint8_t*>(p);
        out.insert(out.end(), b, b + n);
    };
    put("tensor_file", 12);
    uint8_t version[2] = {1, 0};
    put(version, 2);
    uint32_t n = uint32_t(fields.size());
    put(&n, 4);
    size_t header = out.size();
    for (const auto& [name, f] : fields)
        header += 2 + name.size() + 2 + 1 + 8 + 8 * f.shape.size();
    uint64_t offset = header;
    for (const auto& [name, f] : fields) {
        uint16_t len = uint16_t(name.size()), ndim = uint16_t(f.shape.size());
        put(&len, 2);
        put(name.data(), name.size());
        put(&ndim, 2);
        put(&f.dtype, 1);
        put(&offset, 8);
        for (uint64_t s : f.shape) put(&s, 8);
        offset += f.data.size();
    }
    for (const auto& [name, f] : fields) put(f.data.data(), f.data.size());
    std::ofstream file(path, std::ios::binary);
    file.write(reinterpret_cast<const char*>(out.data()), std::streamsize(out.size()));
    file.close();
    return bool(file);
}

namespace {

// The fields a BRDF file must have, with their types and ranks checked.
struct Fields {
    const std::string& path;
    const TensorFields& all;
    const TensorField& get(const char* name, uint8_t dtype, size_t rank) const {
        for (const auto& [n, f] : all) {
            if (n != name) continue;
            if (f.dtype != dtype || f.shape.size() != rank)
                fail(path, std::string("field '") + name + "' must be a " +
                               (dtype == kFloat32 ? "float32" : "uint8") +
                               " tensor of rank " + std::to_string(rank));
            return f;
        }
        fail(path,
             std::string("not a measured BRDF: the field '") + name + "' is missing");
    }
    std::vector<float> floats(const char* name, const TensorField& f) const {
        std::vector<float> v(f.data.size() / 4);
        if (!v.empty()) std::memcpy(v.data(), f.data.data(), v.size() * 4);
        for (float x : v)
            if (!std::isfinite(x))
                fail(path, std::string("field '") + name +
                               "' holds a value that is not finite");
        return v;
    }
    // A parameter's values: at least one, strictly increasing.
    std::vector<float> axis(const char* name) const {
        std::vector<float> v = floats(name, get(name, kFloat32, 1));
        if (v.empty()) fail(path, std::string("field '") + name + "' is empty");
        for (size_t i = 1; i < v.size(); ++i)
            if (!(v[i] > v[i - 1]))
                fail(path, std::string("field '") + name + "' is not increasing");
        return v;
    }
};

}  // namespace

std::shared_ptr<const MeasuredBrdf> MeasuredBrdf::load(const std::string& path) {
    // Scenes use a few files for many materials: each is read once.
    static std::mutex lock;
    static std::map<std::string, std::weak_ptr<const MeasuredBrdf>> loaded;
    std::lock_guard<std::mutex> hold(lock);
    if (auto it = loaded.find(path); it != loaded.end())
        if (auto p = it->second.lock()) return p;

    TensorFields all = read_tensor_file(path);
    Fields fs{path, all};
    std::vector<float> theta_i = fs.axis("theta_i"), phi_i = fs.axis("phi_i"),
                       wavelengths = fs.axis("wavelengths");
    const TensorField& ndf = fs.get("ndf", kFloat32, 2);
    const TensorField& sigma = fs.get("sigma", kFloat32, 2);
    const TensorField& vndf = fs.get("vndf", kFloat32, 4);
    const TensorField& luminance = fs.get("luminance", kFloat32, 4);
    const TensorField& spectra = fs.get("spectra", kFloat32, 5);
    const TensorField& description = fs.get("description", kUInt8, 1);
    if (fs.get("jacobian", kUInt8, 1).shape[0] != 1)
        fail(path, "field 'jacobian' must hold one value");
    const uint64_t np = phi_i.size(), nt = theta_i.size(), nl = wavelengths.size();
    auto shape_is = [&](const TensorField& f, std::vector<uint64_t> s) {
        return f.shape == s;
    };
    const auto& ls = luminance.shape;
    if (!(vndf.shape[0] == np && vndf.shape[1] == nt))
        fail(path, "field 'vndf' must be [phi_i, theta_i, n, m]");
    if (!(ls[0] == np && ls[1] == nt && ls[2] == ls[3]))
        fail(path, "field 'luminance' must be [phi_i, theta_i, n, n]");
    if (!shape_is(spectra, {np, nt, nl, ls[2], ls[3]}))
        fail(path,
             "field 'spectra' must be [phi_i, theta_i, wavelengths, n, n] with the "
             "luminance's n");
    for (const TensorField* f : {&ndf, &sigma, &vndf, &luminance})
        if (f->shape[f->shape.size() - 1] < 2 || f->shape[f->shape.size() - 2] < 2 ||
            f->shape[f->shape.size() - 1] > (1u << 16) ||
            f->shape[f->shape.size() - 2] > (1u << 16))
            fail(path, "each table must have from 2 to 65536 values a side");

    std::shared_ptr<MeasuredBrdf> b(new MeasuredBrdf);
    b->description_.assign(description.data.begin(), description.data.end());
    while (!b->description_.empty() && b->description_.back() == '\0')
        b->description_.pop_back();
    b->isotropic_ = np <= 2;
    if (!b->isotropic_ && std::lrint(2 * kPi / (phi_i.back() - phi_i.front())) != 1)
        fail(path,
             "an anisotropic BRDF measured over part of the circle of azimuths (a "
             "symmetry reduction) is not supported");
    // Densities and areas below 0 (a measurement's noise) are taken as 0, so that the
    // CDFs rise; the spectra keep theirs, clamped to 0 where evaluated, as pbrt-v4 does.
    auto table = [&](const char* name, const TensorField& f,
                     std::vector<std::vector<float>> params, bool distribution,
                     bool positive = true) {
        size_t r = f.shape.size();
        std::vector<float> v = fs.floats(name, f);
        if (positive)
            for (float& x : v) x = std::max(x, 0.0f);
        return Tabulated2D(std::move(v), int(f.shape[r - 1]), int(f.shape[r - 2]),
                           std::move(params), distribution);
    };
    b->ndf_ = table("ndf", ndf, {}, false);
    b->sigma_ = table("sigma", sigma, {}, false);
    b->vndf_ = table("vndf", vndf, {phi_i, theta_i}, true);
    b->luminance_ = table("luminance", luminance, {phi_i, theta_i}, true);
    b->spectra_ = table("spectra", spectra, {phi_i, theta_i, wavelengths}, false, false);

    // The RGB table: each node's spectrum (piecewise linear in wavelength) as linear
    // sRGB under D65, by weights per measured wavelength (the colour of a spectrum that
    // is 1 there and 0 at the others), since the colour is linear in the spectrum.
    std::vector<Color> weight(nl);
    for (uint64_t k = 0; k < nl; ++k) {
        std::vector<double> hat;
        for (uint64_t i = 0; i < nl; ++i) {
            hat.push_back(wavelengths[i]);
            hat.push_back(i == k ? 1 : 0);
        }
        weight[k] = tabulated_spectrum_rgb(hat, false);
    }
    std::vector<float> s = fs.floats("spectra", spectra);
    const uint64_t nodes = ls[2] * ls[3];
    std::vector<float> rgb(np * nt * 3 * nodes);
    for (uint64_t slice = 0; slice < np * nt; ++slice)
        for (uint64_t i = 0; i < nodes; ++i) {
            Color c;
            for (uint64_t k = 0; k < nl; ++k)
                c += weight[k] * std::max(0.0, double(s[(slice * nl + k) * nodes + i]));
            for (int ch = 0; ch < 3; ++ch)
                rgb[(slice * 3 + ch) * nodes + i] = float(c[ch]);
        }
    b->rgb_ = Tabulated2D(std::move(rgb), int(ls[3]), int(ls[2]),
                          {phi_i, theta_i, {0, 1, 2}}, false);

    // The albedo seen from the normal: the sampling estimator over a stratified grid.
    Color sum;
    const int n = 32;
    Vector3 wo(0, 0, 1);
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x)
            if (auto bs = b->sample(wo, {(x + 0.5) / n, (y + 0.5) / n}, nullptr))
                sum += bs->f * (std::abs(bs->wi.z) / bs->pdf);
    b->albedo_ = sum / double(n * n);
    loaded[path] = b;
    return b;
}

Color MeasuredBrdf::reflectance(Point2 u, double phi_o, double theta_o,
                                const double* lambda) const {
    Color r;
    for (int c = 0; c < 3; ++c) {
        double p[3] = {phi_o, theta_o, lambda ? lambda[c] : double(c)};
        r[c] = std::max(0.0, (lambda ? spectra_ : rgb_).eval(u, p));
    }
    return r;
}

Color MeasuredBrdf::f(Vector3 wo, Vector3 wi, const double* lambda) const {
    if (wo.z * wi.z <= 0) return {};
    if (wo.z < 0) {
        wo = -wo;
        wi = -wi;
    }
    Vector3 wm = wo + wi;
    if (length_squared(wm) == 0) return {};
    wm = normalize(wm);
    double theta_o = theta_of(wo), phi_o = phi_of(wo);
    double theta_m = theta_of(wm), phi_m = phi_of(wm);
    Point2 u_wo{theta_to_u(theta_o), phi_to_u(phi_o)};
    Point2 u_wm{theta_to_u(theta_m), phi_to_u(isotropic_ ? phi_m - phi_o : phi_m)};
    u_wm.y -= std::floor(u_wm.y);
    double params[2] = {phi_o, theta_o};
    Tabulated2D::Result ui = vndf_.invert(u_wm, params);
    if (!ui.ok) return {};  // the visible normals have no mass there
    Color fr = reflectance(ui.p, phi_o, theta_o, lambda);
    double s = sigma_.eval(u_wo);
    if (!(s > 0)) return {};
    return fr * (ndf_.eval(u_wm) / (4 * s * wi.z));
}

std::optional<BsdfSample> MeasuredBrdf::sample(Vector3 wo, Point2 u,
                                               const double* lambda) const {
    bool flip = wo.z <= 0;
    if (flip) wo = -wo;
    double theta_o = theta_of(wo), phi_o = phi_of(wo);
    double params[2] = {phi_o, theta_o};
    Tabulated2D::Result lum = luminance_.sample(u, params);
    if (!(lum.pdf > 0)) return std::nullopt;
    Tabulated2D::Result m = vndf_.sample(lum.p, params);
    if (!(m.pdf > 0)) return std::nullopt;
    double phi_m = u_to_phi(m.p.y), theta_m = u_to_theta(m.p.x);
    if (isotropic_) phi_m += phi_o;
    double sin_m = std::sin(theta_m);
    Vector3 wm(sin_m * std::cos(phi_m), sin_m * std::sin(phi_m), std::cos(theta_m));
    double cos_om = dot(wo, wm);
    Vector3 wi = wm * (2 * cos_om) - wo;
    if (wi.z <= 0 || cos_om <= 0) return std::nullopt;
    Point2 u_wo{theta_to_u(theta_o), phi_to_u(phi_o)};
    double s = sigma_.eval(u_wo);
    if (!(s > 0)) return std::nullopt;
    BsdfSample bs;
    bs.f = reflectance(lum.p, phi_o, theta_o, lambda) * (ndf_.eval(m.p) / (4 * s * wi.z));
    // Densities: the unit square's over the normal's solid angle (its Jacobian
    // 2 pi^2 u sin theta), then the reflection's 1 / (4 wo.wm).
    bs.pdf =
        lum.pdf * m.pdf / (4 * cos_om * std::max(2 * kPi * kPi * m.p.x * sin_m, 1e-6));
    bs.wi = flip ? -wi : wi;
    bs.flags = kBxdfReflection | kBxdfGlossy;
    if (!(bs.pdf > 0) || !std::isfinite(bs.pdf)) return std::nullopt;
    return bs;
}

double MeasuredBrdf::pdf(Vector3 wo, Vector3 wi) const {
    if (wo.z * wi.z <= 0) return 0;
    if (wo.z < 0) {
        wo = -wo;
        wi = -wi;
    }
    Vector3 wm = wo + wi;
    if (length_squared(wm) == 0) return 0;
    wm = normalize(wm);
    double theta_o = theta_of(wo), phi_o = phi_of(wo);
    double theta_m = theta_of(wm), phi_m = phi_of(wm);
    Point2 u_wm{theta_to_u(theta_m), phi_to_u(isotropic_ ? phi_m - phi_o : phi_m)};
    u_wm.y -= std::floor(u_wm.y);
    double params[2] = {phi_o, theta_o};
    Tabulated2D::Result ui = vndf_.invert(u_wm, params);
    double lum = luminance_.eval(ui.p, params);
    double sin_m = std::sqrt(wm.x * wm.x + wm.y * wm.y);
    double jacobian = 4 * dot(wo, wm) * std::max(2 * kPi * kPi * u_wm.x * sin_m, 1e-6);
    return ui.pdf * lum / jacobian;
}

// --- the lobe ---

Color MeasuredLobe::f(const Vector3& wo, const Vector3& wi, TransportMode) const {
    return brdf->f(wo, wi, spectral ? lambda : nullptr);
}

std::optional<BsdfSample> MeasuredLobe::sample(const Vector3& wo, double, Point2 u,
                                               TransportMode) const {
    return brdf->sample(wo, u, spectral ? lambda : nullptr);
}

double MeasuredLobe::pdf(const Vector3& wo, const Vector3& wi, TransportMode) const {
    return brdf->pdf(wo, wi);
}

Color MeasuredLobe::albedo() const { return brdf->albedo(); }

}  // namespace snell
