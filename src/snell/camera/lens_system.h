// A real camera lens traced element by element (pbrt-v4's RealisticCamera, after Kolb,
// Mitchell and Hanrahan 1995): a prescription of spherical interfaces and an aperture
// stop, focused by moving the whole lens against the film, rays sampled over the exit
// pupil and weighted by the film's exposure. Vignetting, distortion, field curvature
// and the bokeh of the stop come from the tracing itself.
#pragma once

#include <string>
#include <vector>

#include "snell/math/ray.h"
#include "snell/math/vector.h"

namespace snell {

// One interface of a prescription, in scene units: its curvature radius (0 for the
// aperture stop; positive when its centre lies toward the film), the distance to the
// next interface toward the film, the index of refraction behind it toward the film (0
// or 1 for air), and its clear aperture's radius.
struct LensInterface {
    double radius = 0;
    double thickness = 0;
    double eta = 1;
    double aperture_radius = 0;
};

// The aperture stop's shape (pbrt-v4's aperture images): its transmission over the
// square [-1, 1]^2 of the stop's radius, row r at y = -1 + 2 (r + 1/2) / height,
// looked up bilinearly (0 outside the square), scaled to a mean of pi / 4 so that the
// lens passes as much light as through the round stop. Empty: the round stop.
struct ApertureMask {
    int width = 0, height = 0;
    std::vector<float> values;
    bool empty() const { return values.empty(); }
    double at(double x, double y) const;  // x, y in [-1, 1]
    // pbrt-v4's built-in shapes: "gaussian", "square", "pentagon", "star" (empty for
    // another name).
    static ApertureMask builtin(const std::string& name);
    // From grey levels, row 0 the image's top (+y), as pbrt-v4 reads an image file.
    static ApertureMask from_image(int width, int height, std::vector<float> top_down);
};

// The lens's own space, pbrt-v4's camera space: the film in the plane z = 0 centred on
// the optical axis, the scene toward +z.
class LensSystem {
  public:
    // From a prescription as lens files give it (pbrt-v4's: each row radius,
    // thickness, eta, aperture diameter, front element first, in millimetres), the
    // stop's diameter (millimetres; clamped to the prescription's, *clamped set then),
    // the film's diagonal (millimetres) and the distance focused on (scene units).
    // Scene units are metres. "" in *why on success, else why the lens cannot be made.
    static LensSystem make(const std::vector<double>& rows_mm, double stop_diameter_mm,
                           double film_diagonal_mm, double focus_distance,
                           std::string* why, bool* clamped = nullptr,
                           ApertureMask aperture = {});

    const std::vector<LensInterface>& interfaces() const { return elements_; }
    double film_diagonal() const { return diagonal_; }
    // The distance from the film to the rear element, and to the front element.
    double rear_z() const { return elements_.back().thickness; }
    double front_z() const;
    // The effective focal length, from the thick-lens approximation (paraxial rays
    // traced each way).
    double focal_length() const { return focal_; }

    // Traces a ray of lens space from the film side through every interface; false if
    // an aperture blocks it or it is totally reflected. *out leaves the front element;
    // *weight (if given) receives the stop's transmission there (1 for a round stop).
    bool trace_from_film(const Ray& r, Ray* out, double* weight = nullptr) const;
    // The same from the scene side toward the film; *out leaves the rear element.
    bool trace_from_scene(const Ray& r, Ray* out) const;

    // The ray of lens space from film point (x, y) through the exit pupil at u, and
    // its weight: cos^4 theta / (pdf * rear_z^2), the exposure of pbrt-v4's camera (0
    // when the lens blocks it).
    double sample(double x, double y, Point2 u, Ray* out) const;

  private:
    // The rear element's points through which film points at distance r0 to r1 from
    // the axis (along +x) see out of the lens: a box in the rear element's plane.
    struct Box {
        double x0 = 0, y0 = 0, x1 = -1, y1 = -1;
        bool empty() const { return !(x1 >= x0 && y1 >= y0); }
    };
    Box bound_exit_pupil(double r0, double r1) const;
    bool thick_lens(double pz[2], double fz[2]) const;

    std::vector<LensInterface> elements_;
    ApertureMask aperture_;
    std::vector<Box> pupils_;  // by distance from the axis, over half the diagonal
    double diagonal_ = 0.035, focal_ = 0;
};

// Reads a lens file as pbrt-v4 writes them: numbers separated by white space, `#` to the
// end of a line a comment (rows of radius, thickness, index, aperture diameter, in
// millimetres). "" on success, else why not (with the line).
std::string read_lens_file(const std::string& path, std::vector<double>* numbers);

}  // namespace snell
