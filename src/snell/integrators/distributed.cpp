#include "snell/integrators/distributed.h"

namespace snell {

Color DistributedIntegrator::li(const Ray& camera_ray, Sampler& sampler,
                                ThreadStats& stats, AovSample* aov,
                                SampledWavelengths* lambda) const {
    RayCounts& counts = stats.rays;
    ++counts.primary;
    Color L, beta(1);
    Ray ray = camera_ray;
    MediumStack media;
    bool specular = true;
    double bsdf_pdf = 0;
    LightSampleContext prev;
    Vertex v;
    // The ambient light, RGB, or as an illuminant spectrum at the path's wavelengths.
    const Color ambient = lambda ? lambda->illuminant(opt_.ambient) : opt_.ambient;
    for (int depth = 0;; ++depth) {
        ShapeHit hit;
        bool found = scene_.intersect(ray, 0, kInfinity, &hit);
        media.absorb(found ? hit.t : kInfinity, &beta, lambda);
        if (!found) {
            L += beta * emitted_escape(ray, specular, prev, bsdf_pdf, lambda);
            break;
        }
        make_vertex(ray, hit, media, &v, lambda);
        if (aov && depth == 0) record_aov(v, hit.t, aov);
        L += beta * emitted_hit(ray, hit, v.isect, specular, prev, bsdf_pdf, lambda);
        if (depth > opt_.max_depth || v.bsdf.empty()) break;
        const Material& m = *v.isect.material;
        Vector3 wo = -ray.direction;
        // The chapter's ambient term stands in for diffuse interreflection.
        L += beta * ambient * m.ambient_reflectance(v.isect, v.bsdf, v.ctx);
        if (v.bsdf.has_non_specular())
            L += beta * sample_direct(v, wo, ray.time, sampler, counts,
                                      SampleLobes::kNonDiffuse);
        double uc = sampler.get_1d();
        Point2 u = sampler.get_2d();
        auto bs =
            v.bsdf.sample(wo, uc, u, TransportMode::kRadiance, SampleLobes::kNonDiffuse);
        if (!bs) break;
        beta *= bs->f * (absdot(bs->wi, v.bsdf.frame().z) / bs->pdf);
        bsdf_pdf = bs->pdf;
        specular = bs->specular();
        prev = {v.isect.point, v.isect.geometric_normal};
        ray = continue_path(v, wo, bs->wi, ray.time, &media, counts);
        if (beta.is_black()) break;
    }
    return L;
}

}  // namespace snell
