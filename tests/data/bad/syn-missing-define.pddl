; expect 31 3:2 expected 'define'
; problem ../good/problem.pddl
(domain d
  (:requirements :strips))
