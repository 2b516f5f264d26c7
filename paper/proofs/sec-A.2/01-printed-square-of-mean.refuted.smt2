; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 01-printed-square-of-mean.refuted.smt2
; proof: sec-A.2 (claims: sec-A.2)
; step 01-printed-square-of-mean: as printed: E[1/N(s)] = E[||f_phi||]^2 (the square of the mean norm)
; expected answer: sat: the step is false as printed; (get-model) prints a counterexample
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const E_abs_f Real) ; E[|f_phi(s)|]
(declare-const E_f2 Real) ; E[f_phi(s)^2]
(declare-const N Real) ; the count of s
(declare-const p_minus Real) ; P(f = -1)
(declare-const p_plus Real) ; P(f = 1)
(declare-const p_zero Real) ; P(f = 0)
(assert (and (= p_minus (/ 1.0 4.0)) (= p_zero (/ 1.0 2.0)) (= p_plus (/ 1.0 4.0)))) ; [definition: the mean of two fair coins]
(assert (= E_f2 (+ (* p_minus 1.0) (* p_zero 0.0) (* p_plus 1.0)))) ; [definition: E[f^2]]
(assert (= E_abs_f (+ (* p_minus 1.0) (* p_zero 0.0) (* p_plus 1.0)))) ; [definition: E[|f|]]
(assert (= N 2.0)) ; [definition: a one-hot state visited twice]
(define-fun goal () Bool (= (* E_abs_f E_abs_f) (/ 1.0 N)))
(assert (not goal))
(check-sat)
(get-model)
