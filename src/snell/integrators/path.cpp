#include "snell/integrators/path.h"

namespace snell {

Color PathIntegrator::li(const Ray& camera_ray, Sampler& sampler, ThreadStats& stats,
                         AovSample* aov, SampledWavelengths* lambda) const {
    RayCounts& counts = stats.rays;
    ++counts.primary;
    Color L, beta(1);
    Ray ray = camera_ray;
    MediumStack media;
    bool specular = true;  // the last scattering was a delta lobe (or the camera)
    bool any_non_specular = false;  // a scattering before was not a delta lobe
    double bsdf_pdf = 0, eta_scale = 1;
    LightSampleContext prev;
    Vertex v;
    for (int depth = 0;; ++depth) {
        ShapeHit hit;
        bool found = scene_.intersect(ray, 0, kInfinity, &hit);
        media.absorb(found ? hit.t : kInfinity, &beta, lambda);
        if (!found) {
            L += beta * emitted_escape(ray, specular, prev, bsdf_pdf, lambda);
            break;
        }
        make_vertex(ray, hit, media, &v, lambda, opt_.regularize && any_non_specular);
        if (aov && depth == 0) record_aov(v, hit.t, aov);
        L += beta * emitted_hit(ray, hit, v.isect, specular, prev, bsdf_pdf, lambda);
        if (depth > opt_.max_depth) break;  // the vertex past the last bounce
        if (v.bsdf.empty()) break;
        Vector3 wo = -ray.direction;
        if (v.bsdf.has_non_specular())
            L +=
                beta * sample_direct(v, wo, ray.time, sampler, counts, SampleLobes::kAll);
        double uc = sampler.get_1d();
        Point2 u = sampler.get_2d();
        auto bs = v.bsdf.sample(wo, uc, u);
        if (!bs) break;
        beta *= bs->f * (absdot(bs->wi, v.bsdf.frame().z) / bs->pdf);
        bsdf_pdf = bs->pdf;
        specular = bs->specular();
        any_non_specular = any_non_specular || !specular;
        prev = {v.isect.point, v.isect.geometric_normal};
        bool through;
        ray = continue_path(v, wo, bs->wi, ray.time, &media, counts, &through);
        if (through) eta_scale *= sqr(bs->eta);
        if (beta.is_black()) break;
        // Russian roulette on the throughput without the radiance scaling of refraction.
        Color rr = beta * eta_scale;
        double m = rr.max_component();
        if (depth + 1 >= opt_.rr_depth && m < 1) {
            double q = std::max(0.0, 1 - m);
            if (sampler.get_1d() < q) break;
            beta = beta / (1 - q);
        }
    }
    return L;
}

}  // namespace snell
