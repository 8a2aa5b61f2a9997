#include "snell/integrators/transport.h"

#include <cmath>

#include "snell/sampling/warp.h"

namespace snell {

TransportIntegrator::TransportIntegrator(const Scene& scene,
                                         std::unique_ptr<Sampler> sampler,
                                         std::unique_ptr<Filter> filter)
    : TileIntegrator(scene, std::move(sampler), std::move(filter)),
      opt_(scene.options),
      strategy_(opt_.strategy == "light"  ? Strategy::kLight
                : opt_.strategy == "bsdf" ? Strategy::kBsdf
                                          : Strategy::kMis) {}

void TransportIntegrator::make_vertex(const Ray& ray, const ShapeHit& hit,
                                      const MediumStack& media, Vertex* v,
                                      SampledWavelengths* lambda, bool regularize) const {
    scene_.fill(ray, hit, &v->isect);
    const IsectPoint& isect = v->isect;
    const Material& m = *isect.material;
    v->entering = dot(ray.direction, isect.geometric_normal) < 0;
    MaterialContext& ctx = v->ctx;
    ctx = MaterialContext{};
    ctx.lambda = lambda;
    ctx.regularize = regularize;
    // The index on the normal's side: where the ray is now when it enters, what lies
    // behind this object's medium when it leaves.
    if (v->entering || !media.contains(isect.object_key)) {
        ctx.exterior_ior = media.ior();
    } else {
        MediumStack behind = media;
        behind.remove(isect.object_key);
        ctx.exterior_ior = behind.ior();
    }
    make_bsdf(m, isect, ctx, &v->bsdf);
}

void TransportIntegrator::cross(const Vertex& v, MediumStack* media) const {
    const Material& m = *v.isect.material;
    double ior = m.interior_ior();
    if (ior <= 0) return;  // an opaque surface or a thin sheet: no medium inside
    if (v.entering)
        media->push({v.isect.object_key, ior, m.interior_absorption()});
    else
        media->remove(v.isect.object_key);
}

Ray TransportIntegrator::spawn(const IsectPoint& isect, const Vector3& dir, double time) {
    Normal3 side = face_forward(isect.geometric_normal, dir);
    Ray r(isect.point + Vector3(side) * isect.error, dir);
    r.time = time;
    r.origin_shape = isect.shape;
    r.origin_prim = isect.prim;
    return r;
}

Ray TransportIntegrator::continue_path(const Vertex& v, const Vector3& wo,
                                       const Vector3& wi, double time, MediumStack* media,
                                       RayCounts& counts, bool* through) const {
    const Normal3& ng = v.isect.geometric_normal;
    bool crossed = dot(wi, ng) * dot(wo, ng) < 0;
    if (crossed) {
        cross(v, media);
        ++counts.refraction;
    } else {
        ++counts.reflection;
    }
    if (through) *through = crossed;
    return spawn(v.isect, wi, time);
}

double importance_shading_factor(const Vector3& wo, const Vector3& wi, const Vector3& ns,
                                 const Normal3& ng) {
    double num = absdot(wo, ns) * absdot(wi, ng);
    double den = absdot(wo, ng) * absdot(wi, ns);
    return den == 0 ? 0 : num / den;
}

std::optional<TransportIntegrator::LightChoice> TransportIntegrator::choose_light(
    const LightSampleContext& ctx, Sampler& sampler) const {
    double ul = sampler.get_1d();
    Point2 u = sampler.get_2d();
    const LightSampler* ls = scene_.light_sampler();
    if (!ls) return std::nullopt;
    auto chosen = ls->sample(ctx, ul);
    if (!chosen || !(chosen->pmf > 0)) return std::nullopt;
    // BSDF sampling alone cannot find delta lights: they keep their light samples.
    if (strategy_ == Strategy::kBsdf && !chosen->light->is_delta()) return std::nullopt;
    auto li = chosen->light->sample_li(ctx, u);
    if (!li || !(li->pdf > 0) || li->L.is_black()) return std::nullopt;
    return LightChoice{chosen->light, chosen->pmf * li->pdf, *li};
}

Color TransportIntegrator::sample_direct(const Vertex& v, const Vector3& wo, double time,
                                         Sampler& sampler, RayCounts& counts,
                                         SampleLobes mis_lobes, bool weighted) const {
    const IsectPoint& isect = v.isect;
    LightSampleContext ctx{isect.point, isect.geometric_normal};
    auto choice = choose_light(ctx, sampler);
    if (!choice) return {};
    const LightLiSample* li = &choice->li;
    Vector3 ns(v.bsdf.frame().z);
    double p_bsdf;
    Color f = v.bsdf.eval(wo, li->wi, &p_bsdf, TransportMode::kRadiance, mis_lobes);
    Color f_all = mis_lobes == SampleLobes::kAll ? f : v.bsdf.f(wo, li->wi);
    double cos = absdot(li->wi, ns);
    f_all *= cos;
    f *= cos;
    if (f_all.is_black()) return {};
    // The shadow ray: from the offset origin to the light's point itself (pbrt's
    // SpawnRayTo), stopping just short of the light's surface. Aiming along wi from the
    // offset origin instead would meet the light's plane before that point, and every
    // grazing light sample would shadow itself.
    Ray shadow = spawn(isect, li->wi, time);
    if (opt_.terminator_offset && dot(li->wi, Vector3(isect.normal)) > 0)
        shadow.origin += isect.terminator_offset;  // Hanika 2021; zero unless smooth
    double tmax = kInfinity;
    if (!std::isinf(li->distance)) {
        Vector3 d = li->p_light - shadow.origin;
        double len = length(d);
        if (!(len > 0)) return {};
        shadow.direction = d / len;
        tmax = len * (1 - 1e-9);
    }
    ++counts.shadow;
    if (scene_.occluded(shadow, 0, tmax)) return {};
    double p_light = choice->p_light;
    Color L = v.ctx.lambda ? choice->light->spectral(li->L, *v.ctx.lambda) : li->L;
    if (!weighted || choice->light->is_delta() || strategy_ == Strategy::kLight)
        return f_all * L / p_light;
    // MIS (power heuristic) for the lobes BSDF sampling also covers (f); the rest of the
    // BSDF (f_all - f) only light samples reach.
    double w = power_heuristic(1, p_light, 1, p_bsdf);
    return ((f_all - f) + f * w) * L / p_light;
}

Color TransportIntegrator::emitted_hit(const Ray& ray, const ShapeHit& hit,
                                       const IsectPoint& isect, bool count_all,
                                       const LightSampleContext& prev, double bsdf_pdf,
                                       const SampledWavelengths* lambda) const {
    const Material& m = *isect.material;
    if (!m.emissive()) return {};
    Color Le = m.emitted(isect, -ray.direction);
    if (Le.is_black()) return Le;
    if (lambda) Le = m.spectral_emission(Le, *lambda);
    if (count_all) return Le;
    // A light the light sampler could have chosen: weigh against that choice.
    const Light* light = scene_.area_light(hit);
    if (!light || strategy_ == Strategy::kBsdf) return Le;
    if (strategy_ == Strategy::kLight) return {};  // light samples found it
    const LightSampler* ls = scene_.light_sampler();
    double p_light = ls->pmf(prev, light) * light->pdf_li(prev, ray.direction, &isect);
    return Le * power_heuristic(1, bsdf_pdf, 1, p_light);
}

Color TransportIntegrator::emitted_escape(const Ray& ray, bool count_all,
                                          const LightSampleContext& prev, double bsdf_pdf,
                                          const SampledWavelengths* lambda) const {
    Color L;
    const LightSampler* ls = scene_.light_sampler();
    for (const Light* env : scene_.infinite_lights()) {
        Color Le = env->Le(ray);
        if (Le.is_black()) continue;
        if (lambda) Le = env->spectral(Le, *lambda);
        if (count_all || strategy_ == Strategy::kBsdf) {
            L += Le;
            continue;
        }
        if (strategy_ == Strategy::kLight) continue;
        double p_light = ls->pmf(prev, env) * env->pdf_li(prev, ray.direction, nullptr);
        L += Le * power_heuristic(1, bsdf_pdf, 1, p_light);
    }
    return L;
}

void TransportIntegrator::record_aov(const Vertex& v, double t, AovSample* aov) {
    aov->albedo = v.bsdf.albedo();
    aov->normal = Vector3(v.bsdf.frame().z);
    aov->depth = t;
}

}  // namespace snell
