#include "snell/image/film.h"

#include <cassert>
#include <cmath>
#include <cstring>
#include <mutex>

#include "snell/util/fixed_point.h"

namespace snell {
namespace {

double luminance(const Color& c) { return c.luminance(); }

}  // namespace

uint64_t Film::bytes_needed(int width, int height, uint32_t aovs) {
    uint64_t per_pixel = sizeof(Sums) + sizeof(uint32_t) + (aovs ? sizeof(AovSums) : 0) +
                         sizeof(Color);  // and the image made from it
    return uint64_t(width) * uint64_t(height) * per_pixel;
}

Film::Film(int width, int height, uint32_t aovs)
    : width_(width),
      height_(height),
      aovs_(aovs),
      sums_(size_t(width) * height),
      count_(size_t(width) * height, 0) {
    if (aovs_ != 0) aov_sums_.resize(sums_.size());
}

void Film::add_sample(int x, int y, const Color& L, double w, const AovSample* aov) {
    size_t i = index(x, y);
    Sums& s = sums_[i];
    for (int c = 0; c < 3; ++c) s.rgb[c] += to_fixed(L[c] * w);
    s.weight += to_fixed(w);
    ++count_[i];
    if (aovs_ == 0) return;
    AovSums& a = aov_sums_[i];
    if (aov) {
        for (int c = 0; c < 3; ++c) {
            a.albedo[c] += to_fixed(aov->albedo[c] * w);
            a.normal[c] += to_fixed(aov->normal[c] * w);
        }
        a.depth += to_fixed(std::min(aov->depth, kMaxSampleValue) * w);
    }
    double l = luminance(L);
    a.lum += to_fixed(l);
    a.lum2 += to_fixed(std::min(l * l, kMaxSampleValue));
}

void Film::enable_splats() {
    if (splats_.empty()) splats_.resize(sums_.size());
}

void Film::add_splat(int x, int y, const Color& L) {
    size_t i = index(x, y);
    Fixed f[3] = {to_fixed(L[0]), to_fixed(L[1]), to_fixed(L[2])};
    std::lock_guard<std::mutex> hold(stripe_lock(i));
    for (int c = 0; c < 3; ++c) splats_[i].rgb[c] += f[c];
}

void Film::merge(const Film& o) {
    assert(o.width_ == width_ && o.height_ == height_ && o.aovs_ == aovs_);
    if (!o.splats_.empty()) {
        enable_splats();
        for (size_t i = 0; i < splats_.size(); ++i)
            for (int c = 0; c < 3; ++c) splats_[i].rgb[c] += o.splats_[i].rgb[c];
    }
    for (size_t i = 0; i < sums_.size(); ++i) {
        for (int c = 0; c < 3; ++c) sums_[i].rgb[c] += o.sums_[i].rgb[c];
        sums_[i].weight += o.sums_[i].weight;
        count_[i] += o.count_[i];
    }
    for (size_t i = 0; i < aov_sums_.size(); ++i) {
        AovSums& a = aov_sums_[i];
        const AovSums& b = o.aov_sums_[i];
        for (int c = 0; c < 3; ++c) {
            a.albedo[c] += b.albedo[c];
            a.normal[c] += b.normal[c];
        }
        a.depth += b.depth;
        a.lum += b.lum;
        a.lum2 += b.lum2;
    }
}

Color Film::pixel(int x, int y) const {
    size_t i = index(x, y);
    const Sums& s = sums_[i];
    double w = from_fixed(s.weight);
    Color c(0);
    if (w != 0)
        c = {from_fixed(s.rgb[0]) / w, from_fixed(s.rgb[1]) / w,
             from_fixed(s.rgb[2]) / w};
    if (!splats_.empty() && count_[i] > 0) {
        double k = 1.0 / count_[i];
        for (int ch = 0; ch < 3; ++ch) c[ch] += from_fixed(splats_[i].rgb[ch]) * k;
    }
    return c;
}

uint64_t Film::total_samples() const {
    uint64_t n = 0;
    for (uint32_t c : count_) n += c;
    return n;
}

Image Film::image() const {
    Image im(width_, height_);
    for (int y = 0; y < height_; ++y)
        for (int x = 0; x < width_; ++x) im.at(x, y) = pixel(x, y);
    return im;
}

std::vector<ImageLayer> Film::aov_layers() const {
    std::vector<ImageLayer> out;
    auto layer = [&](const char* name, std::vector<std::string> ch, auto value) {
        ImageLayer l{name, std::move(ch), Image(width_, height_)};
        for (size_t i = 0; i < sums_.size(); ++i) {
            double w = from_fixed(sums_[i].weight);
            l.image.pixels[i] = value(aov_sums_[i], w, count_[i]);
        }
        out.push_back(std::move(l));
    };
    auto avg = [](const Fixed* f, double w) {
        if (w == 0) return Color(0);
        return Color(from_fixed(f[0]) / w, from_fixed(f[1]) / w, from_fixed(f[2]) / w);
    };
    if (aovs_ & kAovAlbedo)
        layer("albedo", {"R", "G", "B"},
              [&](const AovSums& a, double w, uint32_t) { return avg(a.albedo, w); });
    if (aovs_ & kAovNormal)
        layer("normal", {"X", "Y", "Z"},
              [&](const AovSums& a, double w, uint32_t) { return avg(a.normal, w); });
    if (aovs_ & kAovDepth)
        layer("depth", {"Z"}, [&](const AovSums& a, double w, uint32_t) {
            return Color(w == 0 ? 0 : from_fixed(a.depth) / w);
        });
    if (aovs_ & kAovVariance)
        layer("variance", {"Y"}, [&](const AovSums& a, double, uint32_t n) {
            if (n < 2) return Color(0);
            double s = from_fixed(a.lum), s2 = from_fixed(a.lum2);
            double var = std::max(0.0, (s2 - s * s / n) / (n - 1));  // of one sample
            return Color(var / n);                                   // of the mean
        });
    return out;
}

bool Film::operator==(const Film& o) const {
    if (width_ != o.width_ || height_ != o.height_ || aovs_ != o.aovs_) return false;
    for (size_t i = 0; i < sums_.size(); ++i) {
        for (int c = 0; c < 3; ++c)
            if (sums_[i].rgb[c] != o.sums_[i].rgb[c]) return false;
        if (sums_[i].weight != o.sums_[i].weight || count_[i] != o.count_[i])
            return false;
    }
    if (splats_.size() != o.splats_.size()) return false;
    for (size_t i = 0; i < splats_.size(); ++i)
        for (int c = 0; c < 3; ++c)
            if (splats_[i].rgb[c] != o.splats_[i].rgb[c]) return false;
    for (size_t i = 0; i < aov_sums_.size(); ++i) {
        const AovSums &a = aov_sums_[i], &b = o.aov_sums_[i];
        for (int c = 0; c < 3; ++c)
            if (a.albedo[c] != b.albedo[c] || a.normal[c] != b.normal[c]) return false;
        if (a.depth != b.depth || a.lum != b.lum || a.lum2 != b.lum2) return false;
    }
    return true;
}

void Film::append_sums(std::string* out) const {
    auto put = [&](const auto& v) {
        out->append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(v[0]));
    };
    put(sums_);
    put(count_);
    put(aov_sums_);
    put(splats_);
}

uint64_t Film::sums_bytes(int width, int height, uint32_t aovs) {
    return uint64_t(width) * uint64_t(height) *
           (sizeof(Sums) + sizeof(uint32_t) + (aovs ? sizeof(AovSums) : 0));
}

uint64_t Film::splat_bytes(int width, int height) {
    return uint64_t(width) * uint64_t(height) * sizeof(SplatSums);
}

bool Film::read_sums(const unsigned char* data, size_t size) {
    uint64_t plain = sums_bytes(width_, height_, aovs_);
    uint64_t splats = splat_bytes(width_, height_);
    if (size == plain + splats && splats > 0)
        enable_splats();
    else if (size != plain)
        return false;
    auto get = [&](auto& v) {
        size_t n = v.size() * sizeof(v[0]);
        if (n == 0) return;  // no AOVs: an empty vector's data() may be null
        std::memcpy(v.data(), data, n);
        data += n;
    };
    get(sums_);
    get(count_);
    get(aov_sums_);
    get(splats_);
    return true;
}

std::vector<unsigned char> Film::pack(int x0, int y0, int x1, int y1) const {
    size_t per = sizeof(Sums) + sizeof(uint32_t) + (aovs_ ? sizeof(AovSums) : 0);
    std::vector<unsigned char> out(size_t(x1 - x0) * size_t(y1 - y0) * per);
    unsigned char* p = out.data();
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
            size_t i = index(x, y);
            std::memcpy(p, &sums_[i], sizeof(Sums));
            std::memcpy(p + sizeof(Sums), &count_[i], sizeof(uint32_t));
            if (aovs_)
                std::memcpy(p + sizeof(Sums) + sizeof(uint32_t), &aov_sums_[i],
                            sizeof(AovSums));
            p += per;
        }
    return out;
}

void Film::clear() {
    std::fill(sums_.begin(), sums_.end(), Sums{});
    std::fill(count_.begin(), count_.end(), 0u);
    std::fill(aov_sums_.begin(), aov_sums_.end(), AovSums{});
}

std::vector<unsigned char> Film::take(int x0, int y0, int x1, int y1) {
    std::vector<unsigned char> out = pack(x0, y0, x1, y1);
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
            size_t i = index(x, y);
            sums_[i] = Sums{};
            count_[i] = 0;
            if (aovs_) aov_sums_[i] = AovSums{};
        }
    return out;
}

bool Film::add_packed(int x0, int y0, int x1, int y1, const unsigned char* data,
                      size_t size) {
    size_t per = sizeof(Sums) + sizeof(uint32_t) + (aovs_ ? sizeof(AovSums) : 0);
    if (x0 < 0 || y0 < 0 || x1 > width_ || y1 > height_ || x0 >= x1 || y0 >= y1 ||
        size != size_t(x1 - x0) * size_t(y1 - y0) * per)
        return false;
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
            size_t i = index(x, y);
            Sums s;
            uint32_t n;
            std::memcpy(&s, data, sizeof s);
            std::memcpy(&n, data + sizeof s, sizeof n);
            for (int c = 0; c < 3; ++c) sums_[i].rgb[c] += s.rgb[c];
            sums_[i].weight += s.weight;
            count_[i] += n;
            if (aovs_) {
                AovSums a;
                std::memcpy(&a, data + sizeof s + sizeof n, sizeof a);
                AovSums& b = aov_sums_[i];
                for (int c = 0; c < 3; ++c)
                    b.albedo[c] += a.albedo[c], b.normal[c] += a.normal[c];
                b.depth += a.depth, b.lum += a.lum, b.lum2 += a.lum2;
            }
            data += per;
        }
    return true;
}

std::vector<unsigned char> Film::pack_splats() const {
    std::vector<unsigned char> out(splats_.size() * sizeof(SplatSums));
    if (!out.empty()) std::memcpy(out.data(), splats_.data(), out.size());
    return out;
}

bool Film::add_packed_splats(const unsigned char* data, size_t size) {
    if (size != sums_.size() * sizeof(SplatSums)) return false;
    enable_splats();
    for (size_t i = 0; i < splats_.size(); ++i) {
        SplatSums s;
        std::memcpy(&s, data + i * sizeof(SplatSums), sizeof s);
        for (int c = 0; c < 3; ++c) splats_[i].rgb[c] += s.rgb[c];
    }
    return true;
}

}  // namespace snell
