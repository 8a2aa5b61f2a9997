// The chapter's material: the local model's coefficients (k_a, k_d, k_s, shininess), the
// weights of the mirror and refracted rays (k_refl, k_refr), the index of refraction of
// the inside, the shadow opacity alpha, Beer-Lambert absorption and emission.
#pragma once

#include <memory>
#include <string>

#include "snell/math/color.h"
#include "snell/shading/texture.h"

namespace snell {

class Material {
  public:
    std::string name;
    std::shared_ptr<Texture> color = std::make_shared<ConstantTexture>(Color(0.8));
    double ambient = 0.1;  // k_a
    double diffuse = 0.9;  // k_d
    double specular = 0;   // k_s
    Color specular_color{1};
    double shininess = 50;
    Color reflect{0};   // k_refl, may tint
    Color transmit{0};  // k_refr, may tint
    double ior = 1;
    bool fresnel = false;
    double opacity = 1;   // alpha: a shadow ray keeps (1 - alpha) * colour
    Color absorption{0};  // per unit length inside
    Color emission{0};

    bool transmissive() const { return transmit.max_component() > 0; }
};

}  // namespace snell
