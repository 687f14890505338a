#include <pbrt/pbrt.h>
#include <pbrt/options.h>
#include <pbrt/bxdfs.h>
#include <pbrt/util/rng.h>
#include <pbrt/util/sampling.h>
#include <cstdio>
using namespace pbrt;

// Writes `pbrt_layered.txt`: for each configuration, pbrt-v4's own
// LayeredBxDF estimates at one `wo` (polar angle in degrees, azimuth 0.3):
// the mean sample weight f·cos/pdf, the integral of f·cos over the upper
// hemisphere by uniform sampling, and the integral of PDF() over it, each with
// its standard error. Built against the libpbrt_lib.a of a pbrt-v4 build whose
// bxdfs.h/.cpp are those of upstream 5f7a606 (shared/bench/pbrt-v4), with its
// include paths and definitions; `name deg sample se eval se pdf se` per line.

template <typename B>
void run(const char *name, const B &b, float deg, int n) {
    float t = deg * Pi / 180, p = 0.3f;
    Vector3f wo(std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t));
    RNG rng(7);
    double as = 0, ae = 0, ap = 0, asq = 0, aesq = 0, apsq = 0;
    for (int i = 0; i < n; ++i) {
        Float uc = rng.Uniform<Float>();
        Point2f u(rng.Uniform<Float>(), rng.Uniform<Float>());
        auto s = b.Sample_f(wo, uc, u, TransportMode::Radiance);
        double w = 0;
        if (s && s->pdf > 0) w = s->f[0] * AbsCosTheta(s->wi) / s->pdf;
        as += w; asq += w * w;
        Point2f v(rng.Uniform<Float>(), rng.Uniform<Float>());
        Vector3f wi = SampleUniformHemisphere(v);
        double e = b.f(wo, wi, TransportMode::Radiance)[0] * wi.z * 2 * Pi;
        ae += e; aesq += e * e;
        double q = b.PDF(wo, wi, TransportMode::Radiance) * 2 * Pi;
        ap += q; apsq += q * q;
    }
    as /= n; ae /= n; ap /= n;
    auto se = [n](double m, double sq) { return std::sqrt((sq / n - m * m) / n); };
    printf("%s %g %.6f %.6f %.6f %.6f %.6f %.6f\n", name, deg, as, se(as, asq), ae, se(ae, aesq), ap, se(ap, apsq));
}

int main() {
    PBRTOptions opt;
    InitPBRT(opt);
    SampledSpectrum zero(0.f);
    // C1: rough coat over diffuse in a scattering slab.
    CoatedDiffuseBxDF c1(DielectricBxDF(1.5, TrowbridgeReitzDistribution(0.3, 0.3)),
                         DiffuseBxDF(SampledSpectrum(0.8f)), 0.3, SampledSpectrum(0.9f), 0.4, 10, 1);
    run("C1", c1, 35, 2000000);
    // C2: rough coat over a rough metal, clear slab.
    CoatedConductorBxDF c2(DielectricBxDF(1.5, TrowbridgeReitzDistribution(0.2, 0.2)),
                           ConductorBxDF(TrowbridgeReitzDistribution(0.4, 0.4), SampledSpectrum(0.2f / 1.5f),
                                         SampledSpectrum(3.5f / 1.5f)),
                           0.01, zero, 0, 10, 1);
    run("C2", c2, 60, 2000000);
    // C3: smooth coat over a rough metal in a scattering slab.
    CoatedConductorBxDF c3(DielectricBxDF(1.33, TrowbridgeReitzDistribution(0, 0)),
                           ConductorBxDF(TrowbridgeReitzDistribution(0.25, 0.25), SampledSpectrum(0.2f / 1.33f),
                                         SampledSpectrum(3.5f / 1.33f)),
                           0.1, SampledSpectrum(0.7f), -0.3, 10, 1);
    run("C3", c3, 20, 2000000);
    // C4: smooth coat over white diffuse, thin and clear, 2 samples.
    CoatedDiffuseBxDF c4(DielectricBxDF(1.5, TrowbridgeReitzDistribution(0, 0)), DiffuseBxDF(SampledSpectrum(0.5f)),
                         0.01, zero, 0, 10, 2);
    run("C4", c4, 50, 2000000);
    return 0;
}
