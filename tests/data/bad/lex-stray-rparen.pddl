; expect 31 6:42 unexpected ')'
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips)
  (:predicates (p))
  (:action a :parameters () :effect (p))))
