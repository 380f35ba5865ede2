// make_shading_scenes' scenes, each a whole glTF document (tools/make_shading_scenes.cpp lists
// them; assets/README.md describes each file).
#pragma once
#include <nlohmann/json.hpp>

namespace shading_scenes {

// lights_colours_glass.cpp
nlohmann::json lightsThree();
nlohmann::json vertexColors();
nlohmann::json alphaMask();
nlohmann::json glassSlab();
nlohmann::json glassPrism();
// material_layers.cpp
nlohmann::json specularLayer();
nlohmann::json volumeGlass();
nlohmann::json clearcoatLayer();
nlohmann::json blendPane();
nlohmann::json glassLantern();

} // namespace shading_scenes
