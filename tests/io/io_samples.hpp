// Small hand-written ASF/AMC/BVH texts shared by the io tests (authored here, not CMU data).
#pragma once

#include <string>

namespace io_samples {

// Root + a chain a -> b, and c beside a; units in inches (length 1), degrees.
inline const std::string kAsf = R"(# a small test skeleton
:version 1.10
:name test
:units
  mass 1.0
  length 1.0
  angle deg
:documentation
  hand-written for the puppetry io tests
:root
   order TX TY TZ RX RY RZ
   axis XYZ
   position 0 0 0
   orientation 0 0 0
:bonedata
  begin
     id 1
     name a
     direction 0 1 0
     length 10
     axis 0 0 90  XYZ
    dof rx
    limits (-180.0 180.0)
  end
  begin
     id 2
     name b
     direction 1 0 0
     length 5
     axis 0 0 0 XYZ
    dof rz rx
    limits (-10.0 10.0)
           (-20.0 20.0)
  end
  begin
     id 3
     name c
     direction 0 0 1
     length 2
     axis 0 0 0 XYZ
  end
:hierarchy
  begin
    root a c
    a b
  end
)";

// Two frames for kAsf.
inline const std::string kAmc = R"(#!OML:ASF test.asf
:FULLY-SPECIFIED
:DEGREES
1
root 1 2 3 0 0 0
a 90
b 30 40
2
root 1.5 2 3 0 0 10
a 45
b -30 0
)";

// A three-joint BVH in centimetres with Z X Y rotation order, an End Site, a 1-channel joint.
inline const std::string kBvh = R"(HIERARCHY
ROOT Hips
{
	OFFSET 0 90 0
	CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
	JOINT Spine
	{
		OFFSET 0 10 0
		CHANNELS 3 Zrotation Xrotation Yrotation
		JOINT Head
		{
			OFFSET 0 50 0
			CHANNELS 1 Xrotation
			End Site
			{
				OFFSET 0 20 0
			}
		}
	}
	JOINT LeftUpLeg
	{
		OFFSET 10 0 0
		CHANNELS 0
		End Site
		{
			OFFSET 0 -45 0
		}
	}
}
MOTION
Frames: 2
Frame Time: 0.0333333
10 90 0 0 0 0 30 20 10 5
20 91 5 90 0 0 0 0 45 -5
)";

}  // namespace io_samples
