; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 02-non-negative.smt2
; proof: sec-A.1.3-argument (claims: sec-A.1.3-argument)
; step 02-non-negative: corrected: a variance is non-negative, Var[X^2] = E[(X^2 - E[X^2])^2] >= 0, so E[X^4] >= 1 for every admissible law
; lemmas: inner_sign
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const m2 Real) ; E[X^2] = 1 (unit variance, zero mean)
(declare-const m4 Real) ; E[X^4]
(declare-const var Real) ; Var[z_1^2] = Var[X^2] = E[X^4] - E[X^2]^2
(assert (= m2 1.0)) ; [definition: A.1.1: E[X] = 0, E[X^2] = 1]
(assert (= var (- m4 (* m2 m2)))) ; [definition: Var[X^2] = E[X^4] - E[X^2]^2 (Eq. A.1 at n = 1)]
(assert (>= var 0.0)) ; [lemma: inner_sign] the mean of a square is >= 0
(define-fun goal () Bool (>= m4 1.0))
(assert (not goal))
(check-sat)
