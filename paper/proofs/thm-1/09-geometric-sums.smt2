; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 09-geometric-sums.smt2
; proof: thm-1 (claims: thm-1, thm-1-proof, sec-4.1.4)
; step 09-geometric-sums: second display, lines 7-8: sum_t gamma^t = 1/(1-gamma) and sum_t gamma^t (1 - eps_T/2)^t = 1/(1 - gamma (1 - eps_T/2)), which is Eq. 4.11
; lemmas: geometric_series, series_linear
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const B Real) ; the right side of Eq. 4.11
(declare-const G1 Real) ; sum_t gamma^t
(declare-const G2 Real) ; sum_t (gamma (1 - eps_T/2))^t
(declare-const L9 Real) ; the series on line 9 of the proof
(declare-const eps_R Real) ; sup reward error (Eq. 4.3)
(declare-const eps_T Real) ; L1 transition error (Eq. 4.2)
(declare-const gamma Real) ; discount, 0 <= gamma < 1
(declare-const q Real) ; 1 - eps_T/2
(assert (and (>= gamma 0.0) (< gamma 1.0))) ; [domain] 0 <= gamma < 1
(assert (and (>= eps_T 0.0) (<= eps_T 2.0))) ; [domain] 0 <= eps_T <= 2 (an L1 distance)
(assert (and (>= eps_R 0.0) (<= eps_R 1.0))) ; [domain] 0 <= eps_R <= 1 (rewards lie in [0, 1])
(assert (= q (- 1.0 (/ eps_T 2.0)))) ; [definition: q]
(assert (=> (and (>= gamma 0.0) (< gamma 1.0)) (= (* G1 (- 1.0 gamma)) 1.0))) ; [lemma: geometric_series] sum_t gamma^t
(assert (let ((a!1 (= (* G2 (- 1.0 (* gamma q))) 1.0)))
  (=> (and (>= (* gamma q) 0.0) (< (* gamma q) 1.0)) a!1))) ; [lemma: geometric_series] sum_t (gamma q)^t, with gamma^t q^t = (gamma q)^t
(assert (= L9 (+ G1 (* (- eps_R 1.0) G2)))) ; [lemma: series_linear] line 11
(assert (let ((a!1 (- 1.0 (* gamma (- 1.0 (/ eps_T 2.0))))))
  (= B (- (/ 1.0 (- 1.0 gamma)) (/ (- 1.0 eps_R) a!1))))) ; [definition: Eq. 4.11 as printed]
(define-fun goal () Bool (= L9 B))
(assert (not goal))
(check-sat)
