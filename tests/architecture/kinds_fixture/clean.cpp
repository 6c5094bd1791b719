CHECK(r.get("x", Kind::Feature));  // "camera", "tracker", "robot" in a comment

CHECK(r.get("y", Kind::Robot));

CHECK(r.get("z", Kind::Estimator));
void f(KindTag<Camera>);
