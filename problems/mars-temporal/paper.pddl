; The paper's example (section 4, problems/mars/paper.pddl) with time: rover A and lander L
; at w2, a rock at w1 to sample and report to the lander, visible from w1. Rover A drives at
; speed 2; w1-w2 is 10 long (5 time units), w1-w3 and w2-w3 are 16 (8 units). Sampling takes
; 8, sending 2 x 1.5. The plan is the paper's, now with times:
;   0.000: (navigate rover-a w2 w1) [5.000]
;   5.001: (sample-rock rover-a rover-a-store w1) [8.000]
;   13.002: (communicate-rock-data rover-a lander-l w1 w1 w2) [3.000]
; makespan 16.002 (each action starts 0.001 after the one it needs, as VAL's -t 0.001 asks).
(define (problem mars-temporal-paper)
  (:domain mars-temporal)
  (:objects
    rover-a - rover
    rover-a-store - store
    lander-l - lander
    dust-storm - storm
    w1 w2 w3 w4 - waypoint)
  (:init
    (at rover-a w2)
    (available rover-a)
    (at-lander lander-l w2)
    (channel-free lander-l)
    (landing-site w2) (landing-site w3) (landing-site w4)
    (path w1 w2) (path w2 w1)
    (path w1 w3) (path w3 w1)
    (path w2 w3) (path w3 w2)
    (visible w1 w2) (visible w1 w3)
    (visible w2 w3) (visible w3 w2)
    (store-of rover-a-store rover-a)
    (empty rover-a-store)
    (rock-at w1)
    (= (distance w1 w2) 10) (= (distance w2 w1) 10)
    (= (distance w1 w3) 16) (= (distance w3 w1) 16)
    (= (distance w2 w3) 16) (= (distance w3 w2) 16)
    (= (speed rover-a) 2)
    (= (sample-time rover-a) 8)
    (= (transmit-time lander-l) 1.5)
    (= (relocation-time lander-l) 20))
  (:goal (communicated-rock-data w1))
  (:metric minimize (total-time)))
