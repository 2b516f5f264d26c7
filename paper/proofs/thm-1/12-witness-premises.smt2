; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 12-witness-premises.smt2
; proof: thm-1 (claims: thm-1, thm-1-proof, sec-4.1.4)
; step 12-witness-premises: Sec. 4.1.4: the pair satisfies the premises: the rows of s1 are eps_T apart in L1, the rewards differ by eps_R, all rewards lie in [0, 1], the estimated row is a distribution
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const eps_R Real) ; sup reward error (Eq. 4.3)
(declare-const eps_T Real) ; L1 transition error (Eq. 4.2)
(declare-const gamma Real) ; discount, 0 <= gamma < 1
(assert (and (>= gamma 0.0) (< gamma 1.0))) ; [domain] 0 <= gamma < 1
(assert (and (>= eps_T 0.0) (<= eps_T 2.0))) ; [domain] 0 <= eps_T <= 2 (an L1 distance)
(assert (and (>= eps_R 0.0) (<= eps_R 1.0))) ; [domain] 0 <= eps_R <= 1 (rewards lie in [0, 1])
(define-fun goal () Bool (let ((a!1 (ite (>= (/ (- eps_T) 2.0) 0.0) (/ (- eps_T) 2.0) (/ eps_T 2.0))))
(let ((a!2 (+ (ite (>= (/ eps_T 2.0) 0.0) (/ eps_T 2.0) (/ (- eps_T) 2.0)) a!1)))
  (and (= a!2 eps_T)
       (>= (- 1.0 eps_R) 0.0)
       (<= (- 1.0 eps_R) 1.0)
       (>= (- 1.0 (/ eps_T 2.0)) 0.0)
       (<= (/ eps_T 2.0) 1.0)))))
(assert (not goal))
(check-sat)
