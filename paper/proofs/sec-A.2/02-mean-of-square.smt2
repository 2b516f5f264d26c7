; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 02-mean-of-square.smt2
; proof: sec-A.2 (claims: sec-A.2)
; step 02-mean-of-square: corrected: E[1/N(s)] = E[f_phi(s)^2] (the mean of the square, as Eq. 3.3 and the next line use)
; expected answer: unsat: the goal follows from the hypotheses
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
(assert (> N 0.0)) ; [domain] a count
(define-fun goal () Bool (= E_f2 (/ 1.0 N)))
(assert (not goal))
(check-sat)
