; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 weighted-mean-core.smt2
; proof: lemmas
; step weighted-mean-core: one term: w o >= w m when w >= 0 and o >= m
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const a Real)
(declare-const m Real)
(declare-const x Real)
(assert (>= a 0.0)) ; [premise: weight]
(assert (>= x m)) ; [premise: o_s >= min_s o_s]
(define-fun goal () Bool (>= (* a x) (* a m)))
(assert (not goal))
(check-sat)
