; expect 31 7:71 undefined function 'speed'
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :typing :durative-actions)
  (:types rover)
  (:predicates (p))
  (:durative-action a :parameters (?r - rover) :duration (= ?duration (speed ?r))
    :condition (at start (p)) :effect (at end (p))))
