// softservo/input_fault.hpp — an optional second interface for a camera or a
// tracker whose input comes from outside the process (a ROS topic, a network
// stream) and can be refused: a malformed message, an image whose declared
// size does not match its data, a stamp from the future. Since API minor 6.
//
//   class MyCamera final : public softservo::Camera, public softservo::InputFault {
//     const char* input_fault() const noexcept override;  // nullptr while the input is sound
//   };
//
// What the host does (it finds the interface by dynamic_cast; the type
// information lives in the SDK library): right after each grab() of the
// camera and each track() of the tracker, on the thread that called it (the
// control thread, or the acquisition thread in wall-clock runs), it asks
// input_fault(). A non-null answer stops the run on a fault before anything
// uses that measurement — no command is sent, every robot is stopped — and
// summary.json's stop_reason carries the text: "fault: camera input
// refused: <text>" (or "tracker input refused: <text>").
//
// A component that refuses its input without saying so can only return
// false from grab() ("camera stream ended or failed") or mark its points
// invalid (the robots are held, then stopped after max_invalid_time); this
// interface is what lets the reason reach the operator.
#pragma once

namespace softservo {

class InputFault {
 public:
  virtual ~InputFault();

  // [acquire] nullptr while every input so far was accepted; once one was
  // refused, why (one line, e.g. "image 640x480 step 100 with 307200 bytes
  // of mono8 on /camera/image_raw"). The text stays valid until the
  // component's next grab() / track() call or its destruction. Called right
  // after grab() / track() on the same thread; must not throw or block.
  virtual const char* input_fault() const noexcept = 0;
};

}  // namespace softservo
