; The paper's example (section 4): rover A and lander L at w2; paths w1-w2, w1-w3, w2-w3 in
; both directions; a rock at w1 to sample and report to the lander, visible from w1.
; w4 is a landing site out of every waypoint's sight: the lander moved there is the paper's
; s_9, where the rover cannot reach a plan state on its own.
(define (problem mars-paper)
  (:domain mars)
  (:objects
    rover-a - rover
    rover-a-store - store
    lander-l - lander
    dust-storm - storm
    w1 w2 w3 w4 - waypoint)
  (:init
    (at rover-a w2)
    (at-lander lander-l w2)
    (landing-site w2) (landing-site w3) (landing-site w4)
    (path w1 w2) (path w2 w1)
    (path w1 w3) (path w3 w1)
    (path w2 w3) (path w3 w2)
    (visible w1 w2) (visible w1 w3)
    (visible w2 w3) (visible w3 w2)
    (store-of rover-a-store rover-a)
    (empty rover-a-store)
    (rock-at w1))
  (:goal (communicated-rock-data w1)))
