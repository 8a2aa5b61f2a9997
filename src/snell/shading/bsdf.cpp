#include "snell/shading/bsdf.h"

namespace snell {
namespace {

// Reflection-only lobes are two-sided: seen from below the shading normal, they are
// evaluated as if both directions were mirrored to the upper side.
bool two_sided(uint32_t flags) { return !(flags & kBxdfTransmission); }

// kNonDiffuse keeps every lobe with a glossy or specular part (a plastic's coat brings
// its base along).
bool eligible(uint32_t flags, SampleLobes lobes) {
    return lobes == SampleLobes::kAll || (flags & (kBxdfGlossy | kBxdfSpecular));
}

Vector3 flip_z(const Vector3& w) { return {w.x, w.y, -w.z}; }

}  // namespace

void Bsdf::add(const Lobe& lobe, const Color& weight) {
    if (n_ == kMaxLobes || weight.is_black()) return;
    Color albedo = std::visit([](const auto& l) { return l.albedo(); }, lobe);
    uint32_t flags = std::visit([](const auto& l) { return l.flags(); }, lobe);
    double select = std::max(0.0, (weight * albedo).average());
    if (!(select > 0)) select = 1e-3 * std::max(0.0, weight.average());
    c_[n_++] = {lobe, weight, select, flags};
}

uint32_t Bsdf::flags() const {
    uint32_t f = 0;
    for (int i = 0; i < n_; ++i) f |= c_[i].flags;
    return f;
}

bool Bsdf::has_non_specular() const {
    for (int i = 0; i < n_; ++i)
        if (c_[i].flags & (kBxdfDiffuse | kBxdfGlossy)) return true;
    return false;
}

int Bsdf::eligible_count(SampleLobes lobes) const {
    int n = 0;
    for (int i = 0; i < n_; ++i) n += eligible(c_[i].flags, lobes);
    return n;
}

double Bsdf::select_total(SampleLobes lobes) const {
    double t = 0;
    for (int i = 0; i < n_; ++i)
        if (eligible(c_[i].flags, lobes)) t += c_[i].select;
    return t;
}

Color Bsdf::f(const Vector3& wo_w, const Vector3& wi_w, TransportMode mode,
              SampleLobes lobes) const {
    Vector3 wo = to_local(wo_w), wi = to_local(wi_w);
    if (wo.z == 0) return {};
    Color r;
    for (int i = 0; i < n_; ++i) {
        const Component& c = c_[i];
        if (!eligible(c.flags, lobes)) continue;
        if ((c.flags & (kBxdfDiffuse | kBxdfGlossy)) == 0) continue;  // delta only
        bool flip = two_sided(c.flags) && wo.z < 0;
        Vector3 o = flip ? flip_z(wo) : wo, in = flip ? flip_z(wi) : wi;
        r += c.weight *
             std::visit([&](const auto& l) { return l.f(o, in, mode); }, c.lobe);
    }
    return r;
}

double Bsdf::pdf(const Vector3& wo_w, const Vector3& wi_w, TransportMode mode,
                 SampleLobes lobes) const {
    Vector3 wo = to_local(wo_w), wi = to_local(wi_w);
    if (wo.z == 0) return 0;
    double total = select_total(lobes);
    if (!(total > 0)) return 0;
    double p = 0;
    for (int i = 0; i < n_; ++i) {
        const Component& c = c_[i];
        if (!eligible(c.flags, lobes)) continue;
        if ((c.flags & (kBxdfDiffuse | kBxdfGlossy)) == 0) continue;
        bool flip = two_sided(c.flags) && wo.z < 0;
        Vector3 o = flip ? flip_z(wo) : wo, in = flip ? flip_z(wi) : wi;
        p += c.select / total *
             std::visit([&](const auto& l) { return l.pdf(o, in, mode); }, c.lobe);
    }
    return p;
}

std::optional<BsdfSample> Bsdf::sample(const Vector3& wo_w, double uc, Point2 u,
                                       TransportMode mode, SampleLobes lobes) const {
    Vector3 wo = to_local(wo_w);
    if (wo.z == 0 || n_ == 0) return std::nullopt;
    double total = select_total(lobes);
    if (!(total > 0)) return std::nullopt;
    // Choose a lobe, and reuse what remains of uc for the lobe's own choice.
    int k = -1;
    double acc = 0, target = uc * total;
    for (int i = 0; i < n_; ++i) {
        if (!eligible(c_[i].flags, lobes)) continue;
        k = i;
        if (target < acc + c_[i].select) break;
        acc += c_[i].select;
    }
    const Component& c = c_[k];
    double pk = c.select / total;
    double uc2 = std::clamp((target - acc) / c.select, 0.0, kOneMinusEpsilon);
    bool flip = two_sided(c.flags) && wo.z < 0;
    Vector3 o = flip ? flip_z(wo) : wo;
    auto s = std::visit([&](const auto& l) { return l.sample(o, uc2, u, mode); }, c.lobe);
    if (!s || !(s->pdf > 0)) return std::nullopt;
    if (flip) s->wi = flip_z(s->wi);
    Vector3 wi = s->wi;
    if (s->specular()) {
        // A delta lobe: no other lobe can produce this direction.
        s->f = s->f * c.weight;
        s->pdf *= pk;
    } else if (pk == 1 && eligible_count(lobes) == 1) {
        // The only lobe: its own value and density are the sum's.
        s->f = s->f * c.weight;
    } else {
        // The whole sum and the mixture density at the sampled direction.
        Vector3 wi_world = to_world(wi);
        s->f = f(wo_w, wi_world, mode, lobes);
        s->pdf = pdf(wo_w, wi_world, mode, lobes);
        if (!(s->pdf > 0)) return std::nullopt;
    }
    s->wi = to_world(wi);
    return s;
}

Color Bsdf::eval(const Vector3& wo_w, const Vector3& wi_w, double* pdf_out,
                 TransportMode mode, SampleLobes lobes) const {
    Vector3 wo = to_local(wo_w), wi = to_local(wi_w);
    *pdf_out = 0;
    if (wo.z == 0) return {};
    double total = select_total(lobes);
    Color r;
    double p = 0;
    for (int i = 0; i < n_; ++i) {
        const Component& c = c_[i];
        if (!eligible(c.flags, lobes)) continue;
        if ((c.flags & (kBxdfDiffuse | kBxdfGlossy)) == 0) continue;
        bool flip = two_sided(c.flags) && wo.z < 0;
        Vector3 o = flip ? flip_z(wo) : wo, in = flip ? flip_z(wi) : wi;
        std::visit(
            [&](const auto& l) {
                r += c.weight * l.f(o, in, mode);
                if (total > 0) p += c.select / total * l.pdf(o, in, mode);
            },
            c.lobe);
    }
    *pdf_out = p;
    return r;
}

Color Bsdf::albedo() const {
    Color a;
    for (int i = 0; i < n_; ++i)
        a += c_[i].weight *
             std::visit([](const auto& l) { return l.albedo(); }, c_[i].lobe);
    return a;
}

Color Bsdf::diffuse_albedo() const {
    Color a;
    for (int i = 0; i < n_; ++i)
        if (c_[i].flags & kBxdfDiffuse)
            a += c_[i].weight *
                 std::visit([](const auto& l) { return l.albedo(); }, c_[i].lobe);
    return a;
}

}  // namespace snell
