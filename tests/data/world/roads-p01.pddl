; A ring s0 - s1 - s2 - s3 - s0 with a chord s0 - s2, all links both ways; truck1 and its
; driver at s0 carry package1 from s1 to s2. package2 at s3 is not in the goal (its
; variable is irrelevant to the translator). s4 is a location no road leads to.
(define (problem roads-p01)
  (:domain roads)
  (:objects s0 s1 s2 s3 s4 truck1 driver1 package1 package2)
  (:init
    (location s0) (location s1) (location s2) (location s3) (location s4)
    (truck truck1) (driver driver1) (package package1) (package package2)
    (link s0 s1) (link s1 s0) (link s1 s2) (link s2 s1) (link s2 s3) (link s3 s2)
    (link s3 s0) (link s0 s3) (link s0 s2) (link s2 s0)
    (at truck1 s0) (at driver1 s0) (empty truck1)
    (at package1 s1) (at package2 s3))
  (:goal (and (at package1 s2) (at truck1 s0))))
