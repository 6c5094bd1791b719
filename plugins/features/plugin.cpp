// The features plugin library: exports the deformation features of the
// paper's Section IV and the contour features (Fourier harmonics, moments,
// a centre line's Bézier fit).
#include "features/angle_feature.hpp"
#include "features/centerline_feature.hpp"
#include "features/curvature_feature.hpp"
#include "features/distance_feature.hpp"
#include "features/fourier_contour_feature.hpp"
#include "features/moments_feature.hpp"
#include "features/point_feature.hpp"

#include <softservo/plugin.hpp>

using namespace softservo;
using namespace softservo::features;

SOFTSERVO_PLUGIN(
    softservo_features,
    describe<PointFeature>("point", "1.0.0", "pixel coordinates (u, v) of one point (eq. 21)", PointFeature::params()),
    describe<DistanceFeature>("distance", "1.0.0",
                              "centroid/midpoint coordinate of points, or its norm from a bias (eq. 22)",
                              DistanceFeature::params()),
    describe<AngleFeature>("angle", "1.0.0", "angle of the line through two points against a reference (eq. 24)",
                           AngleFeature::params()),
    describe<CurvatureFeature>("curvature", "1.0.0",
                               "quasi-curvature of three points via the circumcentre (eqs. 26-27)",
                               CurvatureFeature::params()),
    describe<FourierContourFeature>(
        "fourier_contour", "1.0.0",
        "first K Fourier harmonics (real, imaginary parts) of a closed outline of N ordered points",
        FourierContourFeature::params()),
    describe<MomentsFeature>("moments", "1.0.0", "area, centroid and orientation of a closed outline (Green's theorem)",
                             MomentsFeature::params()),
    describe<CenterlineFeature>(
        "centerline", "1.0.0", "Bezier control points fitted by least squares to an open outline (a rod's centre line)",
        CenterlineFeature::params()))
