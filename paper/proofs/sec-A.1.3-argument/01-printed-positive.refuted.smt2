; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 01-printed-positive.refuted.smt2
; proof: sec-A.1.3-argument (claims: sec-A.1.3-argument)
; step 01-printed-positive: as printed: 'variance must always be positive', here for Var[z_1^2] of a zero-mean unit-variance law; the coin refutes it (its Var[z_1^2] is 0)
; expected answer: sat: the step is false as printed; (get-model) prints a counterexample
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const m2 Real) ; E[X^2] = 1 (unit variance, zero mean)
(declare-const m4 Real) ; E[X^4]
(declare-const p Real) ; P(X = 1) for a two-atom law
(declare-const var Real) ; Var[z_1^2] = Var[X^2] = E[X^4] - E[X^2]^2
(assert (= m2 1.0)) ; [definition: A.1.1: E[X] = 0, E[X^2] = 1]
(assert (= var (- m4 (* m2 m2)))) ; [definition: Var[X^2] = E[X^4] - E[X^2]^2 (Eq. A.1 at n = 1)]
(assert (= p (/ 1.0 2.0))) ; [definition: the coin: X = +1 or -1 with probability 1/2]
(assert (= m4 (+ (* p 1.0) (* (- 1.0 p) 1.0)))) ; [definition: E[C^4] = 1/2 1^4 + 1/2 (-1)^4]
(define-fun goal () Bool (> var 0.0))
(assert (not goal))
(check-sat)
(get-model)
