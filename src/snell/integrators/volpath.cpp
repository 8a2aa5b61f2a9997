#include "snell/integrators/volpath.h"

#include <cmath>

#include "snell/sampling/warp.h"

namespace snell {

VolPathIntegrator::VolPathIntegrator(const Scene& scene, std::unique_ptr<Sampler> sampler,
                                     std::unique_ptr<Filter> filter)
    : TransportIntegrator(scene, std::move(sampler), std::move(filter)) {}

void VolPathIntegrator::cross_media(const Vertex& v, MediumStack* media) const {
    const Material& m = *v.isect.material;
    const Medium* volume = v.isect.interior;
    double ior = m.is_interface() ? media->ior() : m.interior_ior();
    if (!m.is_interface() && ior <= 0) return;  // opaque, or a thin sheet
    if (v.entering) {
        MediumStack::Medium e{v.isect.object_key, ior, m.interior_absorption()};
        e.volume = volume;
        media->push(e);
    } else {
        media->remove(v.isect.object_key);
    }
}

Color VolPathIntegrator::transmittance(Ray r, const Point3& target, bool infinite,
                                       double tmax, MediumStack media, Sampler& sampler,
                                       RayCounts& counts,
                                       const SampledWavelengths* lambda) const {
    Color tr(1);
    for (int crossings = 0; crossings < 256; ++crossings) {
        ++counts.shadow;
        ShapeHit hit;
        bool found = scene_.intersect(r, 0, tmax, &hit);
        double seg = found ? hit.t : tmax;
        if (const Medium* m = media.volume())
            tr *= m->transmittance_ray(
                r, seg, [&] { return sampler.get_1d(); }, lambda);
        media.absorb(seg, &tr, lambda);
        if (!found) return tr;
        if (tr.is_black()) return {};
        IsectPoint isect;
        scene_.fill(r, hit, &isect);
        if (!isect.material->is_interface()) return {};
        Vertex v;
        v.isect = isect;
        v.entering = dot(r.direction, isect.geometric_normal) < 0;
        cross_media(v, &media);
        Ray next = spawn(isect, r.direction, r.time);
        if (!infinite) {
            Vector3 d = target - next.origin;
            double len = length(d);
            if (!(len > 0)) return tr;
            next.direction = d / len;
            tmax = len * (1 - 1e-9);
        }
        r = next;
    }
    return {};
}

template <class F, class O, class M>
Color VolPathIntegrator::direct(const LightSampleContext& ctx, double time,
                                Sampler& sampler, RayCounts& counts, F&& f, O&& origin,
                                M&& media_toward,
                                const SampledWavelengths* lambda) const {
    auto choice = choose_light(ctx, sampler);
    if (!choice) return {};
    const LightLiSample* li = &choice->li;
    double p_f = 0;
    Color fv = f(li->wi, &p_f);
    if (fv.is_black()) return {};
    Ray shadow(origin(li->wi), li->wi);
    shadow.time = time;
    bool infinite = std::isinf(li->distance);
    double tmax = kInfinity;
    if (!infinite) {
        Vector3 d = li->p_light - shadow.origin;
        double len = length(d);
        if (!(len > 0)) return {};
        shadow.direction = d / len;
        tmax = len * (1 - 1e-9);
    }
    Color tr(1);
    if (scene_.has_media()) {
        tr = transmittance(shadow, li->p_light, infinite, tmax, media_toward(li->wi),
                           sampler, counts, lambda);
        if (tr.is_black()) return {};
    } else {
        // No medium and no interface anywhere: path's shadow ray (any hit).
        ++counts.shadow;
        if (scene_.occluded(shadow, 0, tmax)) return {};
    }
    double p_light = choice->p_light;
    Color L = lambda ? choice->light->spectral(li->L, *lambda) : li->L;
    if (choice->light->is_delta() || strategy_ == Strategy::kLight)
        return fv * tr * L / p_light;
    return fv * tr * L * (power_heuristic(1, p_light, 1, p_f) / p_light);
}

Color VolPathIntegrator::li(const Ray& camera_ray, Sampler& sampler, ThreadStats& stats,
                            AovSample* aov, SampledWavelengths* lambda) const {
    RayCounts& counts = stats.rays;
    ++counts.primary;
    Color L, beta(1);
    Ray ray = camera_ray;
    MediumStack media;
    media.set_base(scene_.camera_medium);
    bool specular = true;  // the last scattering was a delta lobe (or the camera)
    bool any_non_specular = false;  // a scattering before was not a delta lobe
    double scatter_pdf = 0, eta_scale = 1;
    LightSampleContext prev;
    Vertex v;
    int depth = 0, crossings = 0;
    bool first_surface = true;
    for (;;) {
        ShapeHit hit;
        bool found = scene_.intersect(ray, 0, kInfinity, &hit);
        double tmax = found ? hit.t : kInfinity;
        // A dielectric's own absorption over the length travelled in it: to the
        // scattering event when the medium inside scatters, else to the hit.
        const Color sigma =
            lambda ? lambda->unbounded(media.absorption()) : media.absorption();
        if (const Medium* m = media.volume()) {
            Color emitted;
            auto ms = m->sample_ray(
                ray, tmax, [&] { return sampler.get_1d(); }, &emitted, lambda);
            L += beta * emitted;
            beta *= ms.weight;
            if (!sigma.is_black())
                beta *= beer_lambert(sigma, ms.scattered ? ms.t : tmax);
            if (beta.is_black()) break;
            if (ms.scattered) {
                // A scattering event: a vertex of the path, as a surface bounce is.
                if (depth > opt_.max_depth) break;
                Point3 p = ray.origin + ray.direction * ms.t;
                Vector3 wo = -ray.direction;
                const HenyeyGreenstein& phase = m->phase();
                LightSampleContext ctx{p, Normal3(0, 0, 0)};
                L += beta * direct(
                                ctx, ray.time, sampler, counts,
                                [&](const Vector3& wi, double* pdf) {
                                    *pdf = phase.p(wo, wi);
                                    return Color(*pdf);
                                },
                                [&](const Vector3&) { return p; },
                                [&](const Vector3&) { return media; }, lambda);
                double pdf;
                Vector3 wi = phase.sample(wo, sampler.get_2d(), &pdf);
                scatter_pdf = pdf;  // f / pdf = 1
                specular = false;
                any_non_specular = true;
                prev = ctx;
                ray = Ray(p, wi);
                ray.time = camera_ray.time;
                ++depth;
                ++counts.reflection;
                double q = std::max(0.0, 1 - (beta * eta_scale).max_component());
                if (depth >= opt_.rr_depth && q > 0) {
                    if (sampler.get_1d() < q) break;
                    beta = beta / (1 - q);
                }
                continue;
            }
        }
        if (!media.volume() && !sigma.is_black()) beta *= beer_lambert(sigma, tmax);
        if (!found) {
            L += beta * emitted_escape(ray, specular, prev, scatter_pdf, lambda);
            break;
        }
        make_vertex(ray, hit, media, &v, lambda, opt_.regularize && any_non_specular);
        if (v.isect.material->is_interface()) {
            // A medium's boundary: the ray goes on unchanged, into or out of it.
            if (++crossings > 1024) break;
            cross_media(v, &media);
            ray = spawn(v.isect, ray.direction, ray.time);
            continue;
        }
        if (aov && first_surface) record_aov(v, hit.t, aov);
        first_surface = false;
        L += beta * emitted_hit(ray, hit, v.isect, specular, prev, scatter_pdf, lambda);
        if (depth > opt_.max_depth) break;  // the vertex past the last bounce
        if (v.bsdf.empty()) break;
        Vector3 wo = -ray.direction;
        const Normal3& ng = v.isect.geometric_normal;
        if (v.bsdf.has_non_specular()) {
            Vector3 ns(v.bsdf.frame().z);
            L += beta * direct(
                            LightSampleContext{v.isect.point, ng}, ray.time, sampler,
                            counts,
                            [&](const Vector3& wi, double* pdf) {
                                return v.bsdf.eval(wo, wi, pdf, TransportMode::kRadiance,
                                                   SampleLobes::kAll) *
                                       absdot(wi, ns);
                            },
                            [&](const Vector3& wi) {
                                Ray s = spawn(v.isect, wi, ray.time);
                                if (opt_.terminator_offset &&
                                    dot(wi, Vector3(v.isect.normal)) > 0)
                                    s.origin += v.isect.terminator_offset;
                                return s.origin;
                            },
                            [&](const Vector3& wi) {
                                MediumStack m = media;
                                if (dot(wi, ng) * dot(wo, ng) < 0) cross_media(v, &m);
                                return m;
                            },
                            lambda);
        }
        double uc = sampler.get_1d();
        Point2 u = sampler.get_2d();
        auto bs = v.bsdf.sample(wo, uc, u);
        if (!bs) break;
        beta *= bs->f * (absdot(bs->wi, v.bsdf.frame().z) / bs->pdf);
        scatter_pdf = bs->pdf;
        specular = bs->specular();
        any_non_specular = any_non_specular || !specular;
        prev = {v.isect.point, ng};
        if (dot(bs->wi, ng) * dot(wo, ng) < 0) {
            cross_media(v, &media);
            eta_scale *= sqr(bs->eta);
            ++counts.refraction;
        } else {
            ++counts.reflection;
        }
        ray = spawn(v.isect, bs->wi, ray.time);
        ++depth;
        if (beta.is_black()) break;
        // Russian roulette on the throughput without the radiance scaling of refraction.
        double m = (beta * eta_scale).max_component();
        if (depth >= opt_.rr_depth && m < 1) {
            double q = std::max(0.0, 1 - m);
            if (sampler.get_1d() < q) break;
            beta = beta / (1 - q);
        }
    }
    return L;
}

}  // namespace snell
