const char* names[] = {"camera", "tracker", "features"};
const char* to_name(softservo::Kind k) {
  switch (k) {
    case Kind::Robot:
      return "r";
    case Kind::World:
      return "w";
    case Kind::Observer:
      return "o";
  }
}
