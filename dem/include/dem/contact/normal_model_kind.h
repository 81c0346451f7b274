#pragma once
// Names of the normal contact models, kept apart so that materials can refer to them.
namespace dem {

/// `pair_default` marks a material pair that uses the simulation's default model. `burgers` is
/// the viscoelastic cohesive law of pitch (normal and tangential, dem/contact/burgers_model.h).
enum class NormalModel { linear, hertz, pair_default, burgers };

}  // namespace dem
