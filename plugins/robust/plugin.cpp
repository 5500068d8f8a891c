// The robust plugin: recognition that holds up beyond the papers' conditions (docs/robust.md). Each node slots into
// the existing graphs: SkinAdaptive is a skin stage (FRAME in, MASK out), HandSelect a gate (MASK in, MASK +
// REGIONS out), HandShapeFeatures and HandLandmarks feature stages (REGIONS in, FEATURES out), GestureSmoother a gesture filter.
#include "face_detect_node.hpp"
#include "gesture_smoother_node.hpp"
#include "gf/plugin.hpp"
#include "hand_landmarks_node.hpp"
#include "hand_select_node.hpp"
#include "hand_shape_features_node.hpp"
#include "skin_adaptive_node.hpp"

static void register_nodes(gf::Registrar& r) {
  r.add<gf::robust::FaceDetectNode>();
  r.add<gf::robust::SkinAdaptiveNode>();
  r.add<gf::robust::HandSelectNode>();
  r.add<gf::robust::HandShapeFeaturesNode>();
  r.add<gf::robust::HandLandmarksNode>();
  r.add<gf::robust::GestureSmootherNode>();
}

GF_PLUGIN("robust", GF_CORE_VERSION, register_nodes)
