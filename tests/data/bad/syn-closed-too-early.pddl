; expect 31 6:3 unexpected text after the end of the domain definition (one ')' too many
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips)
  (:predicates (p)))
  (:action a :parameters () :effect (p)))
