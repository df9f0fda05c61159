; expect 34 7:44 comparison '>'
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips)
  (:predicates (p))
  (:functions (fuel))
  (:action a :parameters () :precondition (> (fuel) 0) :effect (p)))
