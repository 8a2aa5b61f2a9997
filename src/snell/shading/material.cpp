#include "snell/shading/material.h"

#include <bit>
#include <cmath>

#include "snell/math/random.h"
#include "snell/shading/fresnel.h"
#include "snell/shading/metals.h"

namespace snell {
namespace {

// The normal of a bump-mapped surface: the displaced point p + h(u, v) n differentiated
// by forward differences in (u, v) (Blinn 1978; pbrt-v4's BumpMap, without the
// curvature term dn/du, which the shapes do not supply).
Normal3 bumped_normal(const FloatTexture& bump, const IsectPoint& isect) {
    if (length_squared(isect.dpdu) == 0 || length_squared(isect.dpdv) == 0)
        return isect.normal;
    constexpr double kDelta = 0.0005;
    double h0 = bump.evaluate(isect);
    IsectPoint s = isect;
    s.uv.x += kDelta;
    s.point = isect.point + isect.dpdu * kDelta;
    double hu = bump.evaluate(s);
    s = isect;
    s.uv.y += kDelta;
    s.point = isect.point + isect.dpdv * kDelta;
    double hv = bump.evaluate(s);
    Vector3 n(isect.normal);
    Vector3 du = isect.dpdu + n * ((hu - h0) / kDelta);
    Vector3 dv = isect.dpdv + n * ((hv - h0) / kDelta);
    Vector3 b = cross(du, dv);
    if (!(length_squared(b) > 0)) return isect.normal;
    b = normalize(b);
    return Normal3(dot(b, n) < 0 ? -b : b);
}

// A tangent-space normal map: RGB in [0,1] read as a direction in (dpdu, bitangent, n).
Normal3 mapped_normal(const Texture& map, bool uv_frame, const IsectPoint& isect) {
    Color c = map.evaluate(isect);
    Vector3 v(2 * c.r - 1, 2 * c.g - 1, 2 * c.b - 1);
    if (!(length_squared(v) > 0)) return isect.normal;
    Frame f = Frame::from_z_tangent(Vector3(isect.normal), isect.dpdu);
    // Where the uvs are mirrored, dp/dv lies on the other side of n x dp/du.
    if (uv_frame && dot(f.y, isect.dpdv) < 0) v.y = -v.y;
    Vector3 n = normalize(f.from_local(normalize(v)));
    return Normal3(n);
}

TrowbridgeReitz roughness(const FloatTexture& u, const FloatTexture& v,
                          const IsectPoint& isect, const MaterialContext& ctx,
                          bool beckmann = false) {
    double au = std::max(0.0, u.evaluate(isect)), av = std::max(0.0, v.evaluate(isect));
    if (ctx.regularize) {  // pbrt-v4's TrowbridgeReitzDistribution::Regularize
        if (au < 0.3) au = std::clamp(2 * au, 0.1, 0.3);
        if (av < 0.3) av = std::clamp(2 * av, 0.1, 0.3);
    }
    return beckmann ? TrowbridgeReitz::beckmann(au, av) : TrowbridgeReitz(au, av);
}

}  // namespace

Color Material::emitted(const IsectPoint& isect, const Vector3& w) const {
    if (!emission) return {};
    if (!two_sided && dot(isect.normal, w) <= 0) return {};
    return emission->evaluate(isect);
}

Color Material::spectral_emission(const Color& value, const SampledWavelengths& l) const {
    if (!emission_spectrum) return l.illuminant(value);
    // The tint: the value over the spectrum's sRGB, channel by channel (by the largest
    // where a channel of that sRGB is near zero).
    const Color& u = emission_spectrum_rgb;
    double m = u.max_component();
    if (!(m > 0)) return {};
    Color tint = u.r > 1e-6 * m && u.g > 1e-6 * m && u.b > 1e-6 * m
                     ? Color(value.r / u.r, value.g / u.g, value.b / u.b)
                     : Color(value.max_component() / m);
    return l.unbounded(tint) * l.sample(*emission_spectrum);
}

void make_bsdf(const Material& m, const IsectPoint& isect, const MaterialContext& ctx,
               Bsdf* bsdf) {
    Normal3 n = isect.normal;
    if (m.bump)
        n = bumped_normal(m.bump, isect);
    else if (m.normal_map)
        n = mapped_normal(*m.normal_map, m.normal_map_uv_frame, isect);
    bsdf->reset(Frame::from_z_tangent(Vector3(n), isect.dpdu), isect.geometric_normal);
    m.add_lobes(isect, ctx, Color(1), bsdf);
}

Bsdf make_bsdf(const Material& m, const IsectPoint& isect, const MaterialContext& ctx) {
    Bsdf bsdf;
    make_bsdf(m, isect, ctx, &bsdf);
    return bsdf;
}

void PhongMaterial::add_lobes(const IsectPoint& isect, const MaterialContext& ctx,
                              const Color& w, Bsdf* bsdf) const {
    const ChapterModel& c = chapter;
    if (c.diffuse > 0)
        bsdf->add(LambertLobe{ctx.albedo(c.color->evaluate(isect)) * c.diffuse}, w);
    if (c.specular > 0)
        bsdf->add(PhongLobe{ctx.albedo(c.specular_color) * c.specular, c.shininess}, w);
    if (c.transmissive()) {
        DielectricLobe d{c.ior / ctx.exterior_ior, TrowbridgeReitz(),
                         ctx.albedo(c.reflect), ctx.albedo(c.transmit)};
        bsdf->add(d, w);
    } else if (!c.reflect.is_black()) {
        bsdf->add(MirrorLobe{ctx.albedo(c.reflect)}, w);
    }
}

void DiffuseMaterial::add_lobes(const IsectPoint& isect, const MaterialContext& ctx,
                                const Color& w, Bsdf* bsdf) const {
    bsdf->add(LambertLobe{ctx.albedo(reflectance_->evaluate(isect))}, w);
}

void DiffuseTransmissionMaterial::add_lobes(const IsectPoint& isect,
                                            const MaterialContext& ctx, const Color& w,
                                            Bsdf* bsdf) const {
    // Each clamped to [0, 1], as pbrt-v4 clamps them (their sum is not checked).
    auto unit = [](Color c) {
        for (int i = 0; i < 3; ++i) c[i] = std::clamp(c[i], 0.0, 1.0);
        return c;
    };
    bsdf->add(LambertLobe{unit(ctx.albedo(reflectance_->evaluate(isect)))}, w);
    bsdf->add(LambertTransmissionLobe{unit(ctx.albedo(transmittance_->evaluate(isect)))},
              w);
}

void ConductorMaterial::add_lobes(const IsectPoint& isect, const MaterialContext& ctx,
                                  const Color& w, Bsdf* bsdf) const {
    // The index relative to the medium outside.
    double e = ctx.exterior_ior;
    Color eta, k;
    if (reflectance) {
        Color r = ctx.albedo(reflectance->evaluate(isect));
        eta = Color(1);
        for (int c = 0; c < 3; ++c) {
            double v = std::clamp(r[c], 0.0, 0.9999);
            k[c] = 2 * std::sqrt(v) / std::sqrt(1 - v);
        }
    } else if (ctx.lambda && !metal_.empty()) {
        for (int i = 0; i < kSpectrumSamples; ++i) {
            MetalIndex m = *metal_spectral(metal_, (*ctx.lambda)[i]);
            eta[i] = m.eta, k[i] = m.k;
        }
    } else {
        eta = ctx.unbounded(eta_->evaluate(isect));
        k = ctx.unbounded(k_->evaluate(isect));
    }
    ConductorLobe l{eta / e, k / e, roughness(ru_, rv_, isect, ctx, beckmann)};
    bsdf->add(l, w);
}

void MeasuredMaterial::add_lobes(const IsectPoint&, const MaterialContext& ctx,
                                 const Color& w, Bsdf* bsdf) const {
    MeasuredLobe l;
    l.brdf = brdf_.get();
    if (ctx.lambda) {
        l.spectral = true;
        for (int i = 0; i < kSpectrumSamples; ++i) l.lambda[i] = (*ctx.lambda)[i];
    }
    bsdf->add(l, w);
}

void DielectricMaterial::add_lobes(const IsectPoint& isect, const MaterialContext& ctx,
                                   const Color& w, Bsdf* bsdf) const {
    Color tint = tint_ ? ctx.albedo(tint_->evaluate(isect)) : Color(1);
    double ior = ior_;
    if (dispersion_ && ctx.lambda) {
        // One index per path: the hero's; the other wavelengths refract elsewhere.
        ctx.lambda->terminate_secondary();
        ior = dispersion_->n((*ctx.lambda)[0]);
    }
    if (thin_) {
        bsdf->add(ThinDielectricLobe{ior}, w * tint);
        return;
    }
    bsdf->add(DielectricLobe{ior / ctx.exterior_ior,
                             roughness(ru_, rv_, isect, ctx, beckmann), Color(1), tint},
              w);
}

PlasticMaterial::PlasticMaterial(TexturePtr reflectance, double ior, FloatTexture r)
    : kd_(std::move(reflectance)), ior_(ior), roughness_(std::move(r)) {
    // Light inside the coat meets it from the denser side: relative index 1 / ior.
    fdr_int_ = fresnel_diffuse_reflectance(1 / ior_);
    if (const Color* c = roughness_.constant(); c && roughness_.pick(*c) >= 1e-3)
        table_ = coat_albedo_table(ior_, roughness_.pick(*c));
}

void PlasticMaterial::add_lobes(const IsectPoint& isect, const MaterialContext& ctx,
                                const Color& w, Bsdf* bsdf) const {
    double a = std::max(0.0, roughness_.evaluate(isect));
    PlasticLobe l{ctx.albedo(kd_->evaluate(isect)), ior_, TrowbridgeReitz(a, a), fdr_int_,
                  table_};
    if (!l.mf.effectively_smooth() && !table_) l.coat_albedo = coat_albedo_table(ior_, a);
    bsdf->add(l, w);
}

void CoatedMaterial::add_lobes(const IsectPoint& isect, const MaterialContext& ctx,
                               const Color& w, Bsdf* bsdf) const {
    LayeredLobe l;
    l.coat = DielectricLobe{coat_.ior / ctx.exterior_ior,
                            roughness(coat_.ru, coat_.rv, isect, ctx)};
    l.thickness = coat_.thickness;
    l.max_depth = coat_.max_depth;
    l.samples = coat_.samples;
    l.pbrt_weights = coat_.pbrt_weights;
    if (reflectance_) {
        l.base = LambertLobe{ctx.albedo(reflectance_->evaluate(isect))};
    } else {
        Color eta, k;
        if (ctx.lambda && !metal_.empty()) {
            for (int i = 0; i < kSpectrumSamples; ++i) {
                MetalIndex m = *metal_spectral(metal_, (*ctx.lambda)[i]);
                eta[i] = m.eta, k[i] = m.k;
            }
        } else if (from_reflectance_) {
            // pbrt-v4's conductor of a given reflectance r at normal incidence in air:
            // eta 1 and k = 2 sqrt(r) / sqrt(1 - r).
            Color r = ctx.albedo(eta_->evaluate(isect));
            for (int i = 0; i < 3; ++i) {
                double v = std::clamp(r[i], 0.0, 0.9999);
                eta[i] = 1;
                k[i] = 2 * std::sqrt(v) / std::sqrt(1 - v);
            }
        } else {
            eta = ctx.unbounded(eta_->evaluate(isect));
            k = ctx.unbounded(k_->evaluate(isect));
        }
        // Under the coat the conductor meets the coat's medium.
        l.base = ConductorLobe{eta / coat_.ior, k / coat_.ior,
                               roughness(ru_, rv_, isect, ctx)};
    }
    bsdf->add(l, w);
}

void MixMaterial::add_lobes(const IsectPoint& isect, const MaterialContext& ctx,
                            const Color& w, Bsdf* bsdf) const {
    double t = std::clamp(amount_.evaluate(isect), 0.0, 1.0);
    if (t < 1) a_->add_lobes(isect, ctx, w * (1 - t), bsdf);
    if (t > 0) b_->add_lobes(isect, ctx, w * t, bsdf);
}

double MixMaterial::interior_ior() const {
    double a = a_->interior_ior(), b = b_->interior_ior();
    return a > 0 ? a : b;
}

void PrincipledMaterial::add_lobes(const IsectPoint& isect, const MaterialContext& ctx,
                                   const Color& w, Bsdf* bsdf) const {
    Color base = ctx.albedo(base_->evaluate(isect));
    double m = std::clamp(metallic_.evaluate(isect), 0.0, 1.0);
    double r = std::clamp(roughness_.evaluate(isect), 0.0, 1.0);
    double t = std::clamp(transmission_.evaluate(isect), 0.0, 1.0);
    TrowbridgeReitz mf(r * r, r * r);
    double ks = std::clamp(specular.evaluate(isect), 0.0, 1.0);
    Color f0(sqr((ior_ - 1) / (ior_ + 1)));
    if (specular_color) {  // the colour may exceed 1 (F0 may not)
        f0 = f0 * ctx.unbounded(specular_color->evaluate(isect));
        for (int c = 0; c < 3; ++c) f0[c] = std::clamp(f0[c], 0.0, 1.0);
    }
    double cc = std::clamp(clearcoat.evaluate(isect), 0.0, 1.0);
    if (cc > 0) {  // one lobe: the coat's weight follows the view
        double rc = std::clamp(clearcoat_roughness.evaluate(isect), 0.0, 1.0);
        GltfClearcoatLobe l;
        l.base = base, l.f0 = f0, l.mf = mf, l.specular = ks;
        l.eta = ior_ / ctx.exterior_ior;
        l.w_metal = m, l.w_transmission = (1 - m) * t, l.w_dielectric = (1 - m) * (1 - t);
        l.coat = cc, l.coat_mf = TrowbridgeReitz(rc * rc, rc * rc);
        bsdf->add(l, w);
        return;
    }
    if (m > 0) bsdf->add(ConductorLobe{base, Color(0), mf, true}, w * m);
    if ((1 - m) * t > 0)
        bsdf->add(DielectricLobe{ior_ / ctx.exterior_ior, mf, Color(1), base},
                  w * ((1 - m) * t));
    if ((1 - m) * (1 - t) > 0) {
        if (ks == 0)  // KHR_materials_specular's 0: the Lambertian base alone
            bsdf->add(LambertLobe{base}, w * ((1 - m) * (1 - t)));
        else
            bsdf->add(GltfDielectricLobe{base, f0, mf, ks}, w * ((1 - m) * (1 - t)));
    }
}

bool AlphaMask::cut_away(const IsectPoint& isect, const Ray& ray) const {
    double a = alpha.evaluate(isect);
    if (cutoff >= 0) return !(a >= cutoff);
    if (a >= 1) return false;
    if (!(a > 0)) return true;
    auto bits = [](double v) { return std::bit_cast<uint64_t>(v); };
    uint64_t h = hash_values({bits(ray.origin.x), bits(ray.origin.y), bits(ray.origin.z),
                              bits(ray.direction.x), bits(ray.direction.y),
                              bits(ray.direction.z), isect.shape, isect.prim});
    return double(h >> 11) * 0x1p-53 >= a;
}

InterfaceMaterial::InterfaceMaterial() {
    chapter.ambient = chapter.diffuse = chapter.specular = 0;
    chapter.transmit = Color(1);
    chapter.opacity = 0;
}

}  // namespace snell
